// The demo base's pretraining: with every base weight trainable the LLaMA's gradients
// equal the float64 PyTorch oracle's (hf_llama_oracle.py, written from the HF math); the
// corpus holds only text the dataset offers, never the task; a few steps lower the loss.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <set>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/json.h"
#include "core/strings.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"
#include "tests/trainer_base_lm/tiny_corpus.h"
#include "tests/trainer_llama/llama_test_util.h"
#include "trainer/base_lm/pretrain.h"
#include "trainer/base_lm/pretrain_corpus.h"
#include "trainer/distributed/single_process_communicator.h"
#include "trainer/finetune/micro_batch.h"
#include "trainer/training/adamw.h"
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

// The weights of a folder as owned float32 tensors (trainable, unlike a mapped load).
std::map<std::string, torch::Tensor> owned_weights(const std::string& dir) {
  auto f = SafetensorsFile::open(dir + "/model.safetensors");
  std::map<std::string, torch::Tensor> w;
  for (const TensorView& v : f->tensors())
    w[v.name] = torch::from_blob(const_cast<uint8_t*>(v.data), v.shape, torch::kFloat32).clone();
  return w;
}

class FullParameterGradients : public ::testing::TestWithParam<bool> {};

TEST_P(FullParameterGradients, MatchTheOracle) {
  MG_REQUIRE_PYTHON("torch,numpy");
  const bool tied = GetParam();
  test::TempDir tmp("fpg");
  const LlamaConfig c = test::tiny_config(/*gqa=*/true, tied);
  write_random_llama(tmp / "m", c, 5, DType::F32);
  const std::vector<std::vector<int64_t>> rows = {{1, 5, 9, 13, 2}, {1, 7, 3, 3, 8, 40, 60, 2}};
  Json ids = Json::array();
  for (const auto& r : rows) {
    Json a = Json::array();
    for (int64_t t : r) a.push_back(t);
    ids.push_back(a);
  }
  auto r = test::run_command(test::python_exe() + " " + MG_LLAMA_ORACLE + " grads " + tmp / "m" + " '" + ids.dump() +
                             "' " + tmp / "grads.safetensors");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  LlamaModel model(c, owned_weights(tmp / "m"), torch::kFloat32, "test");
  model.set_base_trainable(true);
  torch::Tensor loss = torch::zeros({});
  for (const auto& row : rows) {
    auto tokens = torch::tensor(row).unsqueeze(0);
    auto hidden = model.forward_hidden(tokens).squeeze(0);  // (T, H)
    loss = loss + model.token_loss(hidden.narrow(0, 0, int64_t(row.size()) - 1),
                                   tokens.squeeze(0).narrow(0, 1, int64_t(row.size()) - 1));
  }
  loss.backward();
  auto want = SafetensorsFile::open(tmp / "grads.safetensors");
  size_t compared = 0;
  for (const auto& [name, p] : model.base_parameters()) {
    const TensorView& v = want->get(name);
    auto ref = torch::from_blob(const_cast<uint8_t*>(v.data), v.shape, torch::kFloat32);
    ASSERT_TRUE(p.grad().defined()) << name;
    const double scale = ref.abs().max().item<double>() + 1e-6;
    EXPECT_LT((p.grad() - ref).abs().max().item<double>() / scale, 1e-4) << name;
    ++compared;
  }
  EXPECT_EQ(compared, want->tensors().size());
  // Frozen again: the LoRA path's custom head loss gives the same value.
  model.set_base_trainable(false);
  torch::NoGradGuard no_grad;
  auto tokens = torch::tensor(rows[1]).unsqueeze(0);
  auto hidden = model.forward_hidden(tokens).squeeze(0);
  auto frozen = model.token_loss(hidden.narrow(0, 0, 7), tokens.squeeze(0).narrow(0, 1, 7));
  model.set_base_trainable(true);
  auto trainable = model.token_loss(hidden.narrow(0, 0, 7), tokens.squeeze(0).narrow(0, 1, 7));
  EXPECT_NEAR(frozen.item<double>(), trainable.item<double>(), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Tied, FullParameterGradients, ::testing::Values(false, true));

// The code lists of tiny_dataset's train sequences, as text.
std::set<std::string> tiny_train_lists() {
  std::set<std::string> lists;
  for (int64_t i = 0; i < 4; ++i) {
    std::string list;
    for (int k = 0; k < 5; ++k) list += (k ? "," : "") + std::to_string(10 * i + k);
    lists.insert(list);
  }
  return lists;
}

TEST(PretrainCorpus, OnlyTrainTextNeverTheTask) {
  MotionsFile m;
  CodesFile c;
  test::tiny_dataset(&m, &c);
  const PretrainCorpus corpus(m, c, "x", 7);
  std::set<std::string> kinds;
  for (int64_t i = 0; i < 300; ++i) {
    const std::string d = corpus.document(i);
    EXPECT_EQ(d, corpus.document(i));  // a pure function of the index
    EXPECT_EQ(d.find("held out"), std::string::npos) << d;     // train split only
    EXPECT_EQ(d.find("Instruction"), std::string::npos) << d;  // never the template
    EXPECT_EQ(d.find("Motion Token"), std::string::npos) << d;
    EXPECT_EQ(d.find("40,41"), std::string::npos) << d;        // val codes
    const bool codes = d.find_first_not_of("0123456789,\n") == std::string::npos;
    const bool text = d.find_first_of("0123456789") == std::string::npos;
    EXPECT_TRUE(codes || text) << "a caption beside codes: " << d;
    kinds.insert(codes ? (d.find('\n') != std::string::npos ? "repeat" : "codes") : "captions");
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"captions", "codes", "repeat"}));
}

// copy documents (copy_share): 3 to 12 codes of the codebook, a line break, the same
// codes; the other kinds keep their stream, so copy_share 0 is the corpus without them.
TEST(PretrainCorpus, CopyDocumentsRepeatRandomCodesInTheirShare) {
  MotionsFile m;
  CodesFile c;
  test::tiny_dataset(&m, &c);
  c.codebook_size = 512;
  const PretrainCorpus plain(m, c, "x", 7), all(m, c, "x", 7, 1.0), half(m, c, "x", 7, 0.5);
  const std::set<std::string> train_lists = tiny_train_lists();
  int copies = 0, codes_seen_above_60 = 0;
  for (int64_t i = 0; i < 400; ++i) {
    const std::string d = all.document(i);
    const size_t nl = d.find('\n');
    ASSERT_NE(nl, std::string::npos) << d;
    const std::string first = d.substr(0, nl);
    EXPECT_EQ(d.substr(nl + 1), first);
    EXPECT_EQ(first.find_first_not_of("0123456789,"), std::string::npos) << d;
    const size_t n = size_t(std::count(first.begin(), first.end(), ',')) + 1;
    EXPECT_GE(n, 3u);
    EXPECT_LE(n, 12u);
    for (const std::string& code : split(first, ',')) {
      EXPECT_LT(std::stoi(code), 512);
      codes_seen_above_60 += std::stoi(code) >= 60;  // beyond every train code: not a train list
    }
    const std::string h = half.document(i);
    const bool copy = h.find('\n') != std::string::npos && !train_lists.count(h.substr(0, h.find('\n')));
    copies += copy;
    if (!copy) {
      EXPECT_EQ(h, plain.document(i)) << "the other kinds keep their documents";
    }
  }
  EXPECT_GT(codes_seen_above_60, 1000);
  EXPECT_GT(copies, 160);  // about half of 400
  EXPECT_LT(copies, 240);
}

// Run documents (runs): a train code list cut into 2 to 6 runs by ';', runs possibly
// empty, each run's codes in their order, in one document of four.
TEST(PretrainCorpus, RunDocumentsCutATrainListBySemicolons) {
  MotionsFile m;
  CodesFile c;
  test::tiny_dataset(&m, &c);
  const PretrainCorpus plain(m, c, "x", 7), runs(m, c, "x", 7, 0.0, true);
  const std::set<std::string> train_lists = tiny_train_lists();
  int run_docs = 0, empty_runs = 0;
  std::set<size_t> counts;
  for (int64_t i = 0; i < 400; ++i) {
    const std::string d = runs.document(i);
    EXPECT_EQ(plain.document(i).find(';'), std::string::npos);
    if (d.find(';') == std::string::npos) continue;
    ++run_docs;
    EXPECT_EQ(d.find_first_not_of("0123456789,;"), std::string::npos) << d;
    const std::vector<std::string> parts = split(d, ';');
    counts.insert(parts.size());
    std::string joined;
    for (const std::string& p : parts) {
      empty_runs += p.empty();
      EXPECT_TRUE(p.empty() || (p.front() != ',' && p.back() != ',')) << d;
      if (!p.empty()) joined += (joined.empty() ? "" : ",") + p;
    }
    EXPECT_TRUE(train_lists.count(joined)) << d;
  }
  EXPECT_GT(run_docs, 400 / 4 - 40);  // one kind in four
  EXPECT_LT(run_docs, 400 / 4 + 40);
  EXPECT_GT(empty_runs, 0);
  EXPECT_EQ(*counts.begin(), 2u);
  EXPECT_EQ(*counts.rbegin(), 6u);
}

// The base starts from LLaMA's training init: matrices N(0, 0.02^2), norms exactly 1.
TEST(PretrainBase, StartsFromLlamaTrainingInit) {
  LlamaConfig cfg = test::tiny_config(/*gqa=*/true, false);
  const auto w = llama_training_init(cfg, 11);
  EXPECT_EQ(w.size(), random_llama_weights(cfg, 11).size());
  for (const auto& [name, t] : w) {
    if (t.dim() == 1) {
      EXPECT_TRUE(torch::equal(t, torch::ones_like(t))) << name;
    } else {
      EXPECT_NEAR(t.std().item<double>(), 0.02, 0.002) << name;
      EXPECT_NEAR(t.mean().item<double>(), 0.0, 0.002) << name;
    }
  }
  EXPECT_TRUE(torch::equal(w.at("model.embed_tokens.weight"), llama_training_init(cfg, 11).at("model.embed_tokens.weight")));
  EXPECT_FALSE(torch::equal(w.at("model.embed_tokens.weight"), llama_training_init(cfg, 12).at("model.embed_tokens.weight")));
}

TEST(PretrainBase, TheLossFalls) {
  MG_REQUIRE_FIXTURES();
  const test::TinyPretrain t;
  const std::unique_ptr<LlamaModel> model = t.model();
  BaseLmOptions o;
  o.pretrain_steps = 40;
  o.pretrain_batch = 8;
  o.pretrain_micro_batch = 4;
  o.pretrain_warmup = 5;
  o.pretrain_lr = 3e-3;
  SingleProcessCommunicator one;
  const PretrainReport r = pretrain_base(*model, t.corpus, t.tokenizer, o, one);
  EXPECT_EQ(r.steps, 40);
  EXPECT_LT(r.last_loss, 0.7 * r.first_loss) << r.first_loss << " -> " << r.last_loss;
  for (const auto& [name, p] : model->base_parameters()) EXPECT_FALSE(p.requires_grad()) << name;
}

// copy_accuracy: a random base predicts none of the held-out copies; the same base trained
// on exactly those documents until it knows them predicts (nearly) all.
TEST(PretrainBase, CopyAccuracyIsNoneForARandomBaseAndAllForOneThatKnowsTheDocuments) {
  MG_REQUIRE_FIXTURES();
  MotionsFile m;
  CodesFile c;
  test::tiny_dataset(&m, &c);
  c.codebook_size = 40;
  const PretrainCorpus corpus(m, c, "x", 7);
  const Tokenizer tok(test::fixture("llama/tokenizer.model"));
  LlamaConfig cfg = test::tiny_config(/*gqa=*/true, false);
  cfg.vocab_size = tok.vocab_size();
  LlamaModel model(cfg, random_llama_weights(cfg, 3), torch::kFloat32, "test");
  const int documents = 2;
  EXPECT_LT(copy_accuracy(model, corpus, tok, documents), 0.2);

  InstructionSplit docs;
  docs.offsets = {0};
  for (int d = 0; d < documents; ++d) {
    docs.tokens.push_back(tok.bos_id());
    for (int t : tok.encode(corpus.held_out_copy(d))) docs.tokens.push_back(t);
    docs.offsets.push_back(int64_t(docs.tokens.size()));
    docs.prompt_len.push_back(1);
  }
  model.set_base_trainable(true);
  model.train(true);
  AdamW adam(model.base_parameters(), {0.9, 0.95, 1e-8, 0.0});
  const MicroBatch mb = make_micro_batch(docs, {0, 1}, 512, LossOn::All, model.device());
  for (int step = 0; step < 60; ++step) {
    summed_token_loss(model, mb).backward();
    adam.step(1e-2);
    adam.zero_grad();
  }
  model.set_base_trainable(false);
  EXPECT_GT(copy_accuracy(model, corpus, tok, documents), 0.9);
}

// A base loaded from its folder aliases the read-only file mapping; making it trainable
// gives it memory of its own, so the optimizer's in-place updates work and the file
// keeps its bytes.
TEST(PretrainBase, AMappedBaseBecomesTrainableAndTheFileStaysIntact) {
  MG_REQUIRE_FIXTURES();
  test::TempDir tmp("mapped-base");
  const Tokenizer tok(test::fixture("llama/tokenizer.model"));
  LlamaConfig cfg = test::tiny_config(/*gqa=*/true, false);
  cfg.vocab_size = tok.vocab_size();
  write_random_llama(tmp / "m", cfg, 3, DType::F32);
  const std::string file_before = read_file(tmp / "m/model.safetensors");
  ModelOptions mo;
  mo.dir = tmp / "m";
  mo.compute_dtype = "float32";
  LoadedLlama loaded = load_llama(mo.dir, mo, nullptr);
  MotionsFile m;
  CodesFile c;
  test::tiny_dataset(&m, &c);
  BaseLmOptions o;
  o.pretrain_steps = 3;
  o.pretrain_batch = 4;
  o.pretrain_micro_batch = 4;
  o.pretrain_warmup = 1;
  const torch::Tensor embed_before = loaded.model->base_parameters().front().second.clone();
  SingleProcessCommunicator one;
  pretrain_base(*loaded.model, PretrainCorpus(m, c, "x", 7), tok, o, one);
  EXPECT_FALSE(torch::equal(loaded.model->base_parameters().front().second, embed_before));
  EXPECT_EQ(read_file(tmp / "m/model.safetensors"), file_before);
}

}  // namespace
}  // namespace mg
