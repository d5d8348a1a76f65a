#include "tests/trainer_generate/generate_test_util.h"

#include "core/atomic_file.h"
#include "dataprep/npy/npy.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"
#include "trainer/llama/llama_model.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg::test {

LlamaConfig tiny_llama_config(int64_t vocab, int64_t hidden) {
  LlamaConfig c;
  c.hidden_size = hidden;
  c.intermediate_size = 2 * hidden;
  c.num_hidden_layers = 2;
  c.num_attention_heads = c.num_key_value_heads = 2;
  c.head_dim = hidden / 2;
  c.vocab_size = vocab;
  c.max_position_embeddings = 512;
  c.rms_norm_eps = 1e-5;
  c.tie_word_embeddings = true;
  return c;
}

std::string llama_tokenizer_path() { return fixture("llama/tokenizer.model"); }

std::string train_small_bpe(const std::string& dir) {
  const char* who[] = {"a person", "a man", "someone", "the figure"};
  const char* verb[] = {"walks", "runs", "jumps", "turns", "waves"};
  const char* how[] = {"forward", "slowly", "in a circle", "to the left"};
  std::vector<std::string> s;
  for (int i = 0; i < 240; ++i) {
    std::string line = std::string(who[i % 4]) + " " + verb[(i / 4) % 5] + " " + how[(i / 20) % 4] + ".";
    line += " Response: " + std::to_string(i % 300) + "," + std::to_string((i * 37) % 300);
    s.push_back(line);
  }
  TokenizerTrainOptions o;
  o.vocab_size = 400;
  train_tokenizer(s, dir + "/bpe", o);
  return dir + "/bpe.model";
}

VqvaeModelOptions tiny_vqvae_options() {
  VqvaeModelOptions o;
  o.nb_code = kTinyCodebook;
  o.code_dim = 8;
  o.width = 12;
  o.depth = 2;
  return o;
}

void write_tiny_vqvae(const std::string& path, const VqvaeModelOptions& o, uint64_t seed) {
  torch::manual_seed(int64_t(seed));
  Vqvae model(263, o);
  {
    // A spread-out codebook so that encoding real clips uses more than one code.
    torch::NoGradGuard g;
    model->quantizer->codebook.normal_(0.0, 1.0);
  }
  save_reference_weights(model, path, {{"source", "generate tests (random)"}});
}

TinyWorld make_tiny_world(const std::string& dir, const std::string& tokenizer, int64_t hidden,
                          uint64_t seed) {
  TinyWorld w;
  w.dir = dir;
  w.model_dir = dir + "/model";
  w.tokenizer = tokenizer;
  w.vqvae = dir + "/vqvae.safetensors";
  make_dirs(w.model_dir);
  w.config = tiny_llama_config(Tokenizer(tokenizer).vocab_size(), hidden);
  write_random_llama(w.model_dir, w.config, seed, DType::F32);
  w.vq = tiny_vqvae_options();
  write_tiny_vqvae(w.vqvae, w.vq, seed);
  w.mean = read_npy_f32(fixture("humanml3d/Mean.npy"));
  w.std = read_npy_f32(fixture("humanml3d/Std.npy"));
  return w;
}

GenerateJob tiny_job(const TinyWorld& w) {
  GenerateJob job;
  job.model.dir = w.model_dir;
  job.model.tokenizer = w.tokenizer;
  job.model.compute_dtype = "float32";
  job.vqvae_weights = w.vqvae;
  job.vqvae = w.vq;
  job.mean = w.mean;
  job.std = w.std;
  job.output_dir = w.dir + "/out";
  job.opts.render_size = 96;
  job.seed = 7;
  return job;
}

std::vector<PromptSpec> mixed_prompts(int64_t n) {
  const char* texts[] = {"a person walks forward.", "someone jumps twice.", "a man waves his left hand.",
                         "the figure turns around slowly.", "a person kicks."};
  const TaskKind tasks[] = {TaskKind::T2M, TaskKind::Init, TaskKind::Last, TaskKind::Key,
                            TaskKind::Inbetween};
  std::vector<PromptSpec> out;
  for (int64_t i = 0; i < n; ++i) {
    PromptSpec p;
    p.name = "p" + std::to_string(i);
    p.text = texts[i % 5];
    p.task = tasks[(i / 5) % 5];
    p.seed_key = uint64_t(i);  // each prompt its own sampling stream, as a prompt file gives
    if (p.task != TaskKind::T2M)
      for (int64_t k = 0; k < 1 + i % 3; ++k) p.condition.push_back((i * 31 + k * 97) % kTinyCodebook);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace mg::test
