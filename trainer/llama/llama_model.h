#pragma once
// LlamaModel: Hugging Face LLaMA math in libtorch, with optional LoRA (PEFT math).
//   x = embed_tokens[tokens]
//   per layer: x += o_proj(attn(rope(q_proj(n1)), rope(k_proj(n1)), v_proj(n1)))
//              x += down_proj(silu(gate_proj(n2)) * up_proj(n2)),  n = RMSNorm(x)
//   logits = lm_head(RMSNorm(x))  (lm_head = embed_tokens when tied)
// RMSNorm: w * (x * rsqrt(mean(x^2) + eps)) computed in float32, as HF does.
// RoPE: HF rotate-half; inv_freq_j = theta^(-2j/hd); positions start at 0 per row.
// Attention: causal, grouped-query (query head h uses KV head h / (nH/nKV)), softmax in
// float32, right padding masked (no query attends to a key at or beyond its row length).
// Frozen weights are buffers (requires_grad false) kept in the dtype they were given
// in; LoRA A/B are the only parameters.
// Shapes: B batch, T/t tokens, H hidden, V vocab, nH/nKV heads, hd head_dim, r rank.
#include <torch/torch.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "checkpoints/safetensors/safetensors.h"
#include "trainer/llama/llama.h"

namespace mg {

// The seven projection names LoRA may target, in the order lora_parameters() lists them.
const std::vector<std::string>& lora_target_names();

// y = x W^T for a frozen W (out, in). A few CPU float32 rows outside autograd (decoding)
// take decode_gemv, which streams W at memory speed; everything else is torch::linear.
torch::Tensor frozen_linear(const torch::Tensor& x, const torch::Tensor& w);

// y = x W^T for a frozen W stored in another dtype than x's, or as int8 codes with
// per-output-row float32 `scales` (W = codes * scale): W is cast or dequantized for the
// product and again in the backward, never kept in x's dtype (frozen_product.cpp says
// why). A W already in x's dtype without scales is frozen_linear.
torch::Tensor frozen_product(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& scales = {});
// Per-output-channel absmax int8: scale_r = max_i |W_ri| / 127, codes = round(W / scale)
// (|error| <= scale_r / 2 per element). Returns (codes (out, in) int8, scales (out) float32).
std::pair<torch::Tensor, torch::Tensor> quantize_int8_rows(const torch::Tensor& w);

// A frozen projection y = x W^T with an optional LoRA branch
// y += (alpha/r) * B(A(dropout(x))), evaluated in the LoRA dtype (PEFT's math).
class AdaptedLinear : public torch::nn::Module {
 public:
  explicit AdaptedLinear(torch::Tensor weight);  // (out, in), kept as given
  // Adds A ~ U(-1/sqrt(in), 1/sqrt(in)) (Kaiming-uniform a=sqrt5) drawn from `gen`
  // (a CPU generator) and B = 0, both in `dtype` on the weight's device.
  void add_lora(int64_t rank, double alpha, double dropout, torch::ScalarType dtype,
                at::Generator& gen);
  torch::Tensor forward(const torch::Tensor& x);  // (..., in) -> (..., out), x's dtype
  bool has_lora() const { return lora_a_.defined(); }
  // merge(): the effective weight becomes W + scale*B*A (a new tensor in W's dtype, the
  // original is kept); unmerge() restores the original exactly. Idempotent.
  void merge();
  void unmerge();
  bool merged() const { return merged_.defined(); }
  // W, or W + scale*B*A computed now (for export), in W's dtype.
  torch::Tensor effective_weight() const;
  void set_alpha(double alpha) { scale_ = alpha / double(lora_a_.size(0)); }
  double scale() const { return scale_; }
  // Replaces W by its int8 codes and per-row scales (quantize_int8_rows). A quantized
  // projection is not merged (merge() keeps the LoRA branch: a merged copy would be a
  // float weight again); effective_weight() is then float32.
  void quantize_int8();
  bool quantized() const { return scales_.defined(); }

  torch::Tensor weight_;   // (out, in) frozen base weight, storage dtype (int8 codes when quantized)
  torch::Tensor scales_;   // (out) float32 when quantized, else undefined
  torch::Tensor merged_;   // (out, in) W + scale*B*A while merged, else undefined
  torch::Tensor lora_a_;   // (r, in) trainable
  torch::Tensor lora_b_;   // (out, r) trainable

 private:
  double scale_ = 0.0, dropout_ = 0.0;
};

class LlamaModel : public torch::nn::Module {
 public:
  // `weights`: every HF tensor name of the checkpoint (docs/formats.md#hugging-face-model-folder)
  // -> tensor, already on the target device and in the storage dtype. Shapes are checked against
  // `c` (mg::Error BadInput naming the tensor). `compute` is the activation dtype.
  LlamaModel(const LlamaConfig& c, const std::map<std::string, torch::Tensor>& weights,
             torch::ScalarType compute, const std::string& source);

  // tokens (B,T) int64; lengths (B) int64 in [1,T], right padding; undefined = all T.
  // Returns logits (B,T,V) float32 (float64 when computing in float64). Positions at or past a row's length are defined but
  // meaningless.
  torch::Tensor forward(const torch::Tensor& tokens, const torch::Tensor& lengths = {});
  // The final-norm hidden states (B,T,H) in the compute dtype, and the head applied to
  // any (..., H) slice of them -> (..., V) float32: lets a loss chunk over T.
  torch::Tensor forward_hidden(const torch::Tensor& tokens, const torch::Tensor& lengths = {});
  torch::Tensor lm_head(const torch::Tensor& hidden);
  // Sum over rows of -log softmax(lm_head(hidden))[target]: hidden (N,H) compute dtype,
  // targets (N) int64 -> scalar float32 (float64 when computing in float64). Equal to
  // cross_entropy(lm_head(hidden), targets, sum) without materialising the (N,V) logits:
  // chunked (chunk_rows rows at a time; 0 = 8 Mi logits, ~32 MB of float32), with the
  // hidden-state gradient formed in the forward (head_loss.cpp). With a trainable base
  // (set_base_trainable) the head needs its own gradient: plain cross-entropy then.
  torch::Tensor token_loss(const torch::Tensor& hidden, const torch::Tensor& targets, int64_t chunk_rows = 0);

  // Incremental decoding: appends tokens (B,t) at positions cache.lengths[b] + i and
  // returns their logits (B,t,V) float32. `counts` (B) int64 in [0,t]: how many of the t
  // tokens of row b are real (right padded); undefined = all t. cache.lengths += counts.
  // Throws mg::Error (BadInput) when a row would exceed the cache's capacity.
  torch::Tensor forward_cached(const torch::Tensor& tokens, KvCache& cache,
                               const torch::Tensor& counts = {});
  // An empty cache for `batch` rows of at most `max_tokens` tokens (compute dtype).
  KvCache new_cache(int64_t batch, int64_t max_tokens) const;

  // Adds fresh LoRA branches per `lora` (targets validated, mg::Error naming a bad one).
  void add_lora(const LoraOptions& lora);
  bool has_lora() const { return !lora_targets_.empty(); }
  const std::vector<std::string>& lora_targets() const { return lora_targets_; }
  int64_t lora_rank() const;
  // PEFT tensor names without the adapter name, stable order (layer, target in
  // lora_target_names() order, A then B):
  // base_model.model.model.layers.N.self_attn.q_proj.lora_A.weight (r, in) ...
  std::vector<std::pair<std::string, torch::Tensor>> lora_parameters();
  int64_t trainable_parameter_count() const;
  void set_lora_alpha(double alpha);
  void merge_lora();
  void unmerge_lora();

  // HF name -> effective weight (merged with LoRA when present), for save_merged. With
  // `wanted`, only the names it accepts are computed and returned (one shard at a time).
  std::vector<std::pair<std::string, torch::Tensor>> export_weights(
      const std::function<bool(const std::string&)>& wanted = nullptr) const;
  // HF name -> the base tensors themselves (no LoRA), and making all of them trainable:
  // full-parameter training of a small base (the demo's pretraining). Needs float32
  // weights (mg::Error otherwise); turning it on first copies every base tensor into
  // memory of its own, so a base mapped from its file can be trained too.
  std::vector<std::pair<std::string, torch::Tensor>> base_parameters() const;
  void set_base_trainable(bool on);
  // model.weights_dtype: int8 — every projection of every layer to int8 codes and
  // per-row scales (embedding, head and norms keep their dtype), and every tensor that
  // still aliases the checkpoint's mapping copied, so the mapping (and the file pages it
  // holds resident) goes once the loader lets it go. `done_with(w)` is called with each
  // projection's original weight once its codes exist (the loader drops its pages then,
  // so the peak holds one projection in both forms, not the whole base).
  void quantize_projections_int8(const std::function<void(const torch::Tensor&)>& done_with = nullptr);
  // finetune.activation_checkpointing: while gradients are recorded, each decoder layer
  // keeps only its input; its activations are recomputed in the backward, with the
  // random state of its forward (LoRA dropout), so loss and gradients equal those
  // without it (checkpointed_block.cpp).
  void set_activation_checkpointing(bool on) { checkpointing_ = on; }
  bool activation_checkpointing() const { return checkpointing_; }
  const LlamaConfig& config() const { return config_; }
  torch::Device device() const { return embed_.device(); }
  torch::ScalarType compute_dtype() const { return compute_; }

 private:
  friend struct CheckpointedBlock;
  struct Layer {
    torch::Tensor input_norm;   // (H)
    torch::Tensor post_norm;    // (H)
    std::map<std::string, std::shared_ptr<AdaptedLinear>> proj;  // q,k,v,o,gate,up,down
  };
  torch::Tensor embed_rows(const torch::Tensor& tokens) const;           // (B,T,H)
  torch::Tensor block(int64_t l, const torch::Tensor& x, const torch::Tensor& cos,
                      const torch::Tensor& sin, const torch::Tensor& mask, KvCache* cache,
                      const torch::Tensor& write_pos);
  torch::Tensor rms_norm(const torch::Tensor& x, const torch::Tensor& w) const;
  std::pair<torch::Tensor, torch::Tensor> rope_tables(const torch::Tensor& positions) const;
  // block() through CheckpointedBlock (checkpointed_block.cpp).
  torch::Tensor checkpointed_block(int64_t l, const torch::Tensor& x, const torch::Tensor& cos,
                                   const torch::Tensor& sin, const torch::Tensor& mask);

  LlamaConfig config_;
  torch::ScalarType compute_;
  std::vector<Layer> layers_;
  std::vector<std::string> lora_targets_;
  torch::Tensor embed_;       // (V, H) frozen
  torch::Tensor final_norm_;  // (H)
  torch::Tensor head_;        // (V, H); aliases embed_ when tied
  torch::Tensor inv_freq_;    // (hd/2) float32
  bool checkpointing_ = false;
};

// Loads an HF model folder (config.json + model.safetensors or sharded index) onto
// `device` ("cpu" | "cuda" | "cuda:N"). On CPU with weights_dtype auto (or equal to the
// file's) the base tensors alias the memory-mapped files (zero copy; the mapping lives
// as long as any tensor). `lora` == nullptr: no LoRA; else fresh LoRA, or the PEFT
// adapter lora->init_adapter. Every tensor of the checkpoint must be consumed and every
// expected one present (mg::Error BadInput naming folder/tensor otherwise). Logs the
// trainable parameter count.
LoadedLlama load_llama(const std::string& hf_dir, const ModelOptions& m,
                       const LoraOptions* lora, const std::string& device = "cpu");

// Writes a random LLaMA in the HF layout (config.json + model.safetensors, or
// model-0000k-of-0000n.safetensors + index when shard_bytes > 0 splits it) for tests,
// benchmarks and the demo. Weights ~ N(0, 1/in), norms ~ 1 + N(0, 0.1^2); `dtype` F32,
// BF16 or F16. Deterministic in `seed`. Writes each file atomically.
void write_random_llama(const std::string& dir, const LlamaConfig& c, uint64_t seed,
                        DType dtype, uint64_t shard_bytes = 0);

// The weights write_random_llama(c, seed, F32) writes, in memory (HF names, float32).
std::map<std::string, torch::Tensor> random_llama_weights(const LlamaConfig& c, uint64_t seed);

// LLaMA's initialisation for training from scratch (Hugging Face's `initializer_range`):
// every matrix N(0, range^2), every norm 1. Small weights matter: pretrained from them
// the demo's base learns to copy from its context within its budget, from N(0, 1/in)
// it does not (docs/method.md#the-demos-base-model). Deterministic in `seed`.
std::map<std::string, torch::Tensor> llama_training_init(const LlamaConfig& c, uint64_t seed,
                                                         double initializer_range = 0.02);

// Torch <-> safetensors dtype codes (F32, BF16, F16, F64, I64, I32); mg::Error otherwise.
torch::ScalarType torch_dtype_of(DType t);
DType safetensors_dtype_of(torch::ScalarType t);

}  // namespace mg
