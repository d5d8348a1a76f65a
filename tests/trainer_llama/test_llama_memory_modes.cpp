// Memory modes of the LLaMA: activation checkpointing (exact: same loss, gradients and
// random stream as without), frozen weights in another dtype (no kept cast copy, same
// gradients), and int8 frozen projections (error bound; the model equals a float model
// holding the dequantized weights).
#include <gtest/gtest.h>

#include "tests/trainer_llama/llama_test_util.h"
#include "trainer/runtime/device.h"

namespace mg::test {
namespace {

LoraOptions lora_with_dropout() {
  LoraOptions lo;
  lo.rank = 4;
  lo.alpha = 8;
  lo.dropout = 0.3;
  lo.targets = {"q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"};
  return lo;
}

struct Step {
  double loss = 0;
  std::vector<torch::Tensor> grads;
  double next_draw = 0;  // the first random number after the step
};

// One training step's loss (mean next-token cross-entropy) and gradients from seed 11.
Step train_step(LlamaModel& m, const std::vector<torch::Tensor>& params, const torch::Tensor& tokens,
                const torch::Tensor& lengths) {
  for (const auto& p : params) p.mutable_grad() = torch::Tensor();
  torch::manual_seed(11);
  m.train();
  const torch::Tensor logits = m.forward(tokens, lengths);
  const int64_t V = logits.size(-1);
  torch::Tensor loss = torch::nn::functional::cross_entropy(
      logits.narrow(1, 0, logits.size(1) - 1).reshape({-1, V}), tokens.narrow(1, 1, tokens.size(1) - 1).reshape(-1));
  loss.backward();
  Step s;
  s.loss = loss.item<double>();
  for (const auto& p : params) s.grads.push_back(p.grad().clone());
  s.next_draw = torch::rand({1}).item<double>();
  return s;
}

void expect_same_step(const Step& a, const Step& b) {
  EXPECT_EQ(a.loss, b.loss);
  ASSERT_EQ(a.grads.size(), b.grads.size());
  for (size_t i = 0; i < a.grads.size(); ++i) EXPECT_TRUE(torch::equal(a.grads[i], b.grads[i])) << "gradient " << i;
  EXPECT_EQ(a.next_draw, b.next_draw);
}

std::vector<torch::Tensor> lora_tensors(LlamaModel& m) {
  std::vector<torch::Tensor> out;
  for (auto& [name, p] : m.lora_parameters()) out.push_back(p);
  return out;
}

// Gives `a` and `b` the same LoRA (seed `lora_seed`) and expects one training step of
// each on a small batch to agree to float rounding.
void expect_close_steps(LlamaModel& a, LlamaModel& b, int lora_seed, double loss_tol) {
  for (LlamaModel* m : {&a, &b}) {
    m->add_lora(lora_with_dropout());
    randomize_lora_b(*m, lora_seed);
  }
  auto [tokens, lengths] = pad_batch(token_rows({9, 6}, a.config().vocab_size, lora_seed));
  const Step sa = train_step(a, lora_tensors(a), tokens, lengths), sb = train_step(b, lora_tensors(b), tokens, lengths);
  EXPECT_NEAR(sa.loss, sb.loss, loss_tol);
  for (size_t i = 0; i < sa.grads.size(); ++i) EXPECT_TRUE(torch::allclose(sa.grads[i], sb.grads[i], 1e-4, 1e-6)) << i;
}

TEST(ActivationCheckpointing, SameLossGradientsAndRandomStream) {
  const LlamaConfig c = tiny_config(true, false);
  LlamaModel m(c, random_llama_weights(c, 5), torch::kFloat32, "test");
  m.add_lora(lora_with_dropout());
  randomize_lora_b(m, 3);
  auto [tokens, lengths] = pad_batch(token_rows({12, 7, 9}, c.vocab_size, 2));
  const std::vector<torch::Tensor> params = lora_tensors(m);
  const Step plain = train_step(m, params, tokens, lengths);
  m.set_activation_checkpointing(true);
  const Step checkpointed = train_step(m, params, tokens, lengths);
  expect_same_step(plain, checkpointed);
  for (const auto& g : checkpointed.grads) EXPECT_GT(g.abs().max().item<double>(), 0.0);
  // Without recording (evaluation, decoding) checkpointing changes nothing.
  torch::NoGradGuard no_grad;
  m.eval();
  m.set_activation_checkpointing(false);
  const torch::Tensor a = m.forward(tokens, lengths);
  m.set_activation_checkpointing(true);
  EXPECT_TRUE(torch::equal(a, m.forward(tokens, lengths)));
}

TEST(ActivationCheckpointing, FullParameterTrainingToo) {
  const LlamaConfig c = tiny_config(false, true);
  LlamaModel m(c, random_llama_weights(c, 6), torch::kFloat32, "test");
  m.set_base_trainable(true);
  auto [tokens, lengths] = pad_batch(token_rows({10, 10}, c.vocab_size, 4));
  std::vector<torch::Tensor> params;
  for (auto& [name, p] : m.base_parameters()) params.push_back(p);
  const Step plain = train_step(m, params, tokens, lengths);
  m.set_activation_checkpointing(true);
  expect_same_step(plain, train_step(m, params, tokens, lengths));
}

TEST(FrozenWeights, Bf16WeightsGiveTheGradientsOfTheirFloat32Copy) {
  const LlamaConfig c = tiny_config(true, false);
  std::map<std::string, torch::Tensor> bf16 = random_llama_weights(c, 7), widened;
  for (auto& [name, t] : bf16) {
    t = t.to(torch::kBFloat16);
    widened[name] = t.to(torch::kFloat32);
  }
  LlamaModel a(c, bf16, torch::kFloat32, "bf16"), b(c, widened, torch::kFloat32, "f32");
  expect_close_steps(a, b, 4, 1e-6);
}

TEST(Int8Weights, QuantizationBoundAndCodes) {
  torch::manual_seed(2);
  torch::Tensor w = torch::randn({17, 40});
  w[3].zero_();
  auto [codes, scales] = quantize_int8_rows(w);
  EXPECT_EQ(codes.scalar_type(), torch::kInt8);
  EXPECT_EQ(scales.scalar_type(), torch::kFloat32);
  EXPECT_EQ(codes.abs().amax(1).max().item<int>(), 127);  // every nonzero row reaches the range's end
  EXPECT_EQ(codes[3].abs().max().item<int>(), 0);
  const torch::Tensor back = codes.to(torch::kFloat32) * scales.unsqueeze(1);
  const torch::Tensor bound = (scales / 2 * (1 + 1e-6)).unsqueeze(1).expand_as(w);
  EXPECT_TRUE((back - w).abs().le(bound).all().item<bool>());
  EXPECT_NEAR(scales[0].item<float>(), w[0].abs().max().item<float>() / 127, 1e-9);
}

TEST(Int8Weights, ModelEqualsAFloatModelOfTheDequantizedWeights) {
  const LlamaConfig c = tiny_config(true, false);
  std::map<std::string, torch::Tensor> w = random_llama_weights(c, 8), dequantized = w;
  for (auto& [name, t] : dequantized)
    if (name.find("_proj.weight") != std::string::npos) {
      auto [codes, scales] = quantize_int8_rows(t);
      t = codes.to(torch::kFloat32) * scales.unsqueeze(1);
    }
  LlamaModel q(c, w, torch::kFloat32, "int8"), f(c, dequantized, torch::kFloat32, "f32");
  q.quantize_projections_int8();
  expect_close_steps(q, f, 5, 1e-5);
  auto [tokens, lengths] = pad_batch(token_rows({9, 6}, c.vocab_size, 6));
  // Merging keeps the branch (no float copy) and leaves the output as it was.
  torch::NoGradGuard no_grad;
  q.eval();
  const torch::Tensor before = q.forward(tokens, lengths);
  q.merge_lora();
  EXPECT_TRUE(torch::equal(before, q.forward(tokens, lengths)));
  // The exported weight is the dequantized one plus the LoRA product, float32.
  for (auto& [name, t] : q.export_weights([](const std::string& n) { return n == "model.layers.0.mlp.up_proj.weight"; }))
    EXPECT_EQ(t.scalar_type(), torch::kFloat32) << name;
}

}  // namespace
}  // namespace mg::test

namespace mg::test {
namespace {

TEST(Int8Weights, LoadedCheckpointIsQuantizedLikeTheModelInMemory) {
  TempDir dir("int8_load");
  const LlamaConfig c = tiny_config(false, false);
  write_random_llama(dir / "bf16", c, 9, DType::BF16);
  ModelOptions m;
  m.weights_dtype = "int8";
  m.compute_dtype = "float32";
  LoadedLlama loaded = load_llama(dir / "bf16", m, nullptr);
  std::map<std::string, torch::Tensor> w = random_llama_weights(c, 9);
  for (auto& [name, t] : w) t = t.to(torch::kBFloat16);
  LlamaModel ref(c, w, torch::kFloat32, "memory");
  ref.quantize_projections_int8();
  for (auto& [name, t] : loaded.model->base_parameters())
    EXPECT_EQ(t.scalar_type(), name.find("_proj.") != std::string::npos ? torch::kInt8 : torch::kBFloat16) << name;
  auto [tokens, lengths] = pad_batch(token_rows({7, 3}, c.vocab_size, 1));
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(loaded.model->forward(tokens, lengths), ref.forward(tokens, lengths)));
  // compute "auto" with bf16 weights: bf16 only where the CPU has bf16 arithmetic
  m.weights_dtype = "auto";
  m.compute_dtype = "auto";
  EXPECT_EQ(load_llama(dir / "bf16", m, nullptr).model->compute_dtype(),
            cpu_has_bf16_arithmetic() ? torch::kBFloat16 : torch::kFloat32);
}

}  // namespace
}  // namespace mg::test
