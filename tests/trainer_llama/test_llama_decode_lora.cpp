// KV-cache decoding, LoRA invariants, PEFT round trip and gradients (C++ only).
#include <gtest/gtest.h>

#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "tests/trainer_llama/llama_test_util.h"
#include "trainer/llama/peft_adapter.h"

namespace mg::test {
namespace {

LoraOptions all_targets(int64_t rank) {
  LoraOptions lo;
  lo.rank = rank;
  lo.alpha = 2.0 * double(rank);
  lo.dropout = 0.0;
  lo.targets = {"q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"};
  return lo;
}

class LlamaFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    write_random_llama(tmp_ / "gqa", tiny_config(true, false), 21, DType::F32);
    rows_ = token_rows({9, 4, 6}, 97, 3);
  }
  TempDir tmp_{"llama_unit"};
  std::vector<std::vector<int64_t>> rows_;
};

// Prefill prompts of different lengths in one right-padded chunk, then feed the rest
// one or two tokens at a time with per-row counts (finished rows feed count 0).
TEST_F(LlamaFixture, KvCacheIncrementalEqualsFullForward) {
  LoadedLlama m = load_llama(tmp_ / "gqa", fp_options(), nullptr);
  torch::NoGradGuard g;
  auto [tokens, lengths] = pad_batch(rows_);
  torch::Tensor full = m.model->forward(tokens, lengths);
  const std::vector<int64_t> prompt = {5, 2, 4};
  KvCache cache = m.model->new_cache(3, 12);
  std::vector<int64_t> done = prompt;
  torch::Tensor first = m.model->forward_cached(tokens.narrow(1, 0, 5), cache, torch::tensor(prompt));
  for (int b = 0; b < 3; ++b)
    EXPECT_LT(rel_err(first[b].narrow(0, 0, prompt[b]), full[b].narrow(0, 0, prompt[b])), 1e-5) << "prefill row " << b;
  for (int step = 0; step < 8; ++step) {
    const int64_t t = step == 1 ? 2 : 1;  // one two-token chunk exercises t > 1 at offsets
    torch::Tensor chunk = torch::zeros({3, t}, torch::kInt64), counts = torch::zeros({3}, torch::kInt64);
    for (int b = 0; b < 3; ++b) {
      const int64_t n = std::min<int64_t>(t, int64_t(rows_[b].size()) - done[b]);
      for (int64_t i = 0; i < n; ++i) chunk[b][i] = rows_[b][done[b] + i];
      counts[b] = n;
    }
    torch::Tensor out = m.model->forward_cached(chunk, cache, counts);
    for (int b = 0; b < 3; ++b) {
      for (int64_t i = 0; i < counts[b].item<int64_t>(); ++i)
        EXPECT_LT(rel_err(out[b][i], full[b][done[b] + i]), 1e-5) << "row " << b << " pos " << done[b] + i;
      done[b] += counts[b].item<int64_t>();
    }
  }
  for (int b = 0; b < 3; ++b) EXPECT_EQ(cache.lengths[b].item<int64_t>(), int64_t(rows_[b].size()));
  EXPECT_THROW(m.model->forward_cached(torch::zeros({3, 4}, torch::kInt64), cache), mg::Error);  // 9 + 4 > 12
}

TEST_F(LlamaFixture, LoraWithZeroBEqualsBaseAndMergeIsExact) {
  LoadedLlama base = load_llama(tmp_ / "gqa", fp_options(), nullptr);
  LoraOptions lo = all_targets(4);
  LoadedLlama m = load_llama(tmp_ / "gqa", fp_options(), &lo);
  auto [tokens, lengths] = pad_batch(rows_);
  torch::NoGradGuard g;
  torch::Tensor want = base.model->forward(tokens, lengths);
  EXPECT_TRUE(torch::equal(m.model->forward(tokens, lengths), want)) << "B = 0 must leave the model unchanged";
  randomize_lora_b(*m.model, 9);
  torch::Tensor unmerged = m.model->forward(tokens, lengths);
  EXPECT_GT(rel_err(unmerged, want), 1e-3) << "the adapters should change the logits";
  m.model->merge_lora();
  EXPECT_LT(rel_err(m.model->forward(tokens, lengths), unmerged), 1e-5);
  m.model->unmerge_lora();
  EXPECT_TRUE(torch::equal(m.model->forward(tokens, lengths), unmerged)) << "unmerge restores the base exactly";
  // the merged HF export reloads as a plain model with the adapted logits
  save_merged(tmp_ / "merged", *m.model, MergedLayout{});
  LoadedLlama merged = load_llama(tmp_ / "merged", fp_options(), nullptr);
  EXPECT_LT(rel_err(merged.model->forward(tokens, lengths), unmerged), 1e-5);
}

TEST_F(LlamaFixture, PeftExportImportRoundTripAndLayout) {
  LoraOptions lo;  // paper defaults: q_proj, v_proj
  lo.rank = 8;
  lo.alpha = 16;
  LoadedLlama m = load_llama(tmp_ / "gqa", fp_options(), &lo);
  randomize_lora_b(*m.model, 4);
  save_peft_adapter(tmp_ / "adapter", *m.model, lo, "tiny-llama");

  Json cfg = Json::parse(read_file(tmp_ / "adapter/adapter_config.json"));
  EXPECT_EQ(cfg.at("peft_type").as_string(), "LORA");
  EXPECT_EQ(cfg.at("task_type").as_string(), "CAUSAL_LM");
  EXPECT_EQ(cfg.at("base_model_name_or_path").as_string(), "tiny-llama");
  EXPECT_EQ(cfg.at("r").as_int(), 8);
  EXPECT_DOUBLE_EQ(cfg.at("lora_alpha").as_double(), 16.0);
  EXPECT_DOUBLE_EQ(cfg.at("lora_dropout").as_double(), 0.05);
  EXPECT_EQ(cfg.at("target_modules").dump(), R"(["q_proj","v_proj"])");
  EXPECT_EQ(cfg.at("bias").as_string(), "none");
  EXPECT_FALSE(cfg.at("fan_in_fan_out").as_bool());
  EXPECT_TRUE(cfg.at("inference_mode").as_bool());
  for (const char* k : {"modules_to_save", "layers_to_transform", "layers_pattern", "revision"})
    EXPECT_TRUE(cfg.at(k).is_null()) << k;

  auto file = SafetensorsFile::open(tmp_ / "adapter/adapter_model.safetensors");
  std::map<std::string, std::vector<int64_t>> want;  // H 48, q 6*8, kv 2*8
  for (int l = 0; l < 2; ++l) {
    const std::string p = "base_model.model.model.layers." + std::to_string(l) + ".self_attn.";
    want[p + "q_proj.lora_A.weight"] = {8, 48};
    want[p + "q_proj.lora_B.weight"] = {48, 8};
    want[p + "v_proj.lora_A.weight"] = {8, 48};
    want[p + "v_proj.lora_B.weight"] = {16, 8};
  }
  std::map<std::string, std::vector<int64_t>> got;
  for (const TensorView& v : file->tensors()) {
    got[v.name] = v.shape;
    EXPECT_EQ(v.dtype, DType::F32) << v.name;
  }
  EXPECT_EQ(got, want);

  ModelOptions mo = fp_options();
  LoraOptions from_file;
  from_file.init_adapter = tmp_ / "adapter";
  LoadedLlama back = load_llama(tmp_ / "gqa", mo, &from_file);
  auto [tokens, lengths] = pad_batch(rows_);
  torch::NoGradGuard g;
  m.model->eval();  // lora_dropout 0.05 is active in training mode
  back.model->eval();
  EXPECT_TRUE(torch::equal(back.model->forward(tokens, lengths), m.model->forward(tokens, lengths)));
  EXPECT_EQ(back.model->trainable_parameter_count(), m.model->trainable_parameter_count());
}

TEST_F(LlamaFixture, GradientsOnlyIntoLoraAndMatchFiniteDifferences) {
  LoraOptions lo = all_targets(2);
  LoadedLlama m = load_llama(tmp_ / "gqa", fp_options("float64"), &lo);
  randomize_lora_b(*m.model, 1);
  m.model->eval();  // no dropout (and lora dropout is 0 anyway)
  auto [tokens, lengths] = pad_batch(rows_);
  torch::manual_seed(3);
  torch::Tensor weights = torch::randn({3, 9, 97}, torch::kFloat64);
  auto loss_of = [&] { return (m.model->forward(tokens, lengths) * weights).sum(); };

  for (const auto& p : m.model->parameters()) EXPECT_TRUE(p.requires_grad());
  EXPECT_EQ(int64_t(m.model->parameters().size()), int64_t(m.model->lora_parameters().size()));
  loss_of().backward();
  auto params = m.model->lora_parameters();
  for (auto& [name, p] : params) {
    ASSERT_TRUE(p.grad().defined()) << name;
    EXPECT_GT(p.grad().abs().max().item<double>(), 0.0) << name;
  }
  torch::NoGradGuard g;
  for (size_t k : {size_t(0), size_t(3), size_t(9), params.size() - 1}) {
    torch::Tensor p = params[k].second.view(-1);
    torch::Tensor grad = params[k].second.grad().view(-1);
    for (int64_t idx : {int64_t(0), p.numel() / 2, p.numel() - 1}) {
      const double keep = p[idx].item<double>(), h = 1e-5;
      p[idx] = keep + h;
      const double up = loss_of().item<double>();
      p[idx] = keep - h;
      const double down = loss_of().item<double>();
      p[idx] = keep;
      const double fd = (up - down) / (2 * h), an = grad[idx].item<double>();
      EXPECT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(fd))) << params[k].first << "[" << idx << "]";
    }
  }
}

TEST_F(LlamaFixture, DropoutOnlyInTraining) {
  LoraOptions lo = all_targets(4);
  lo.dropout = 0.5;
  LoadedLlama m = load_llama(tmp_ / "gqa", fp_options(), &lo);
  randomize_lora_b(*m.model, 2);
  auto [tokens, lengths] = pad_batch(rows_);
  torch::NoGradGuard g;
  m.model->eval();
  torch::Tensor a = m.model->forward(tokens, lengths), b = m.model->forward(tokens, lengths);
  EXPECT_TRUE(torch::equal(a, b));
  m.model->train();
  EXPECT_FALSE(torch::equal(m.model->forward(tokens, lengths), a));
}

TEST(LoraCount, PaperModelsFromConfigArithmetic) {
  LlamaConfig c13;
  c13.hidden_size = 5120, c13.intermediate_size = 13824, c13.num_hidden_layers = 40;
  c13.num_attention_heads = c13.num_key_value_heads = 40, c13.head_dim = 128, c13.vocab_size = 32000;
  LlamaConfig c7 = c13;
  c7.hidden_size = 4096, c7.intermediate_size = 11008, c7.num_hidden_layers = 32;
  c7.num_attention_heads = c7.num_key_value_heads = 32;
  LoraOptions lo;  // r 64 on q_proj, v_proj
  EXPECT_EQ(lora_parameter_count(c13, lo), 52428800);
  EXPECT_EQ(lora_parameter_count(c7, lo), 33554432);
  EXPECT_EQ(base_parameter_count(c13), 13015864320LL);
  EXPECT_EQ(base_parameter_count(c7), 6738415616LL);
}

TEST(LoraCount, BuiltModelMatchesArithmetic) {
  TempDir tmp("llama_count");
  const LlamaConfig c = tiny_config(true, true);
  write_random_llama(tmp / "m", c, 1, DType::BF16);
  LoraOptions lo = all_targets(3);
  LoadedLlama m = load_llama(tmp / "m", ModelOptions(), &lo);
  EXPECT_EQ(m.model->trainable_parameter_count(), lora_parameter_count(c, lo));
  for (auto& [name, p] : m.model->lora_parameters()) EXPECT_EQ(p.scalar_type(), torch::kFloat32) << name;
  EXPECT_EQ(m.model->compute_dtype(), torch::kBFloat16);  // auto = the file's dtype
}

}  // namespace
}  // namespace mg::test
