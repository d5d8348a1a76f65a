#include "tests/trainer_base_lm/tiny_corpus.h"

#include "tests/common/test_env.h"
#include "tests/trainer_llama/llama_test_util.h"

namespace mg::test {

void tiny_dataset(MotionsFile* m, CodesFile* c) {
  m->ids = {"a", "b", "c", "d", "e", "f"};
  m->feature_dim = 263;
  m->offsets = {0, 1, 2, 3, 4, 5, 6};
  m->features.assign(6 * 263, 0.f);
  const char* caps[] = {"a person walks forward.", "someone jumps twice.", "a person waves.",
                        "a person squats.", "held out one.", "held out two."};
  for (int i = 0; i < 6; ++i) {
    m->caption_text.push_back(caps[i]);
    m->caption_tokens.push_back("");
    m->caption_motion.push_back(i);
    m->caption_start.push_back(0);
    m->caption_end.push_back(0);
  }
  m->splits = {{"train", {0, 1, 2, 3}}, {"val", {4}}, {"test", {5}}};
  c->ids = m->ids;
  c->offsets = {0};
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 5; ++k) c->codes.push_back(int16_t(10 * i + k));
    c->offsets.push_back(int64_t(c->codes.size()));
    c->motion.push_back(i);
    c->start.push_back(0);
  }
  c->splits = {{"train", {0, 1, 2, 3}}, {"val", {4}}, {"test", {5}}};
}

namespace {
PretrainCorpus tiny_corpus() {
  MotionsFile m;
  CodesFile c;
  tiny_dataset(&m, &c);
  return PretrainCorpus(m, c, "x", 7);
}
LlamaConfig config_for(const Tokenizer& tok) {
  LlamaConfig cfg = tiny_config(/*gqa=*/true, false);
  cfg.vocab_size = tok.vocab_size();
  return cfg;
}
}  // namespace

TinyPretrain::TinyPretrain()
    : corpus(tiny_corpus()), tokenizer(fixture("llama/tokenizer.model")), config(config_for(tokenizer)) {}

std::unique_ptr<LlamaModel> TinyPretrain::model() const {
  return std::make_unique<LlamaModel>(config, random_llama_weights(config, 3), torch::kFloat32, "test");
}

}  // namespace mg::test
