// write_random_llama: a random LLaMA in the HF layout, for tests, benchmarks and the demo.
// Each tensor is drawn from its own generator (seed, tensor index), so sharding does not
// change the values; shards are generated and written one at a time to bound memory.
#include <cstdio>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

struct PlannedTensor {
  std::string name;
  std::vector<int64_t> shape;
  bool norm = false;  // RMSNorm weight: 1 + N(0, 0.1^2) instead of N(0, 1/in)
};

std::vector<PlannedTensor> plan_tensors(const LlamaConfig& c) {
  const int64_t H = c.hidden_size, I = c.intermediate_size, hd = c.head_dim;
  const int64_t q = c.num_attention_heads * hd, kv = c.num_key_value_heads * hd;
  std::vector<PlannedTensor> out = {{"model.embed_tokens.weight", {c.vocab_size, H}}};
  for (int64_t l = 0; l < c.num_hidden_layers; ++l) {
    const std::string p = "model.layers." + std::to_string(l) + ".";
    out.push_back({p + "input_layernorm.weight", {H}, true});
    out.push_back({p + "self_attn.q_proj.weight", {q, H}});
    out.push_back({p + "self_attn.k_proj.weight", {kv, H}});
    out.push_back({p + "self_attn.v_proj.weight", {kv, H}});
    out.push_back({p + "self_attn.o_proj.weight", {H, q}});
    out.push_back({p + "post_attention_layernorm.weight", {H}, true});
    out.push_back({p + "mlp.gate_proj.weight", {I, H}});
    out.push_back({p + "mlp.up_proj.weight", {I, H}});
    out.push_back({p + "mlp.down_proj.weight", {H, I}});
  }
  out.push_back({"model.norm.weight", {H}, true});
  if (!c.tie_word_embeddings) out.push_back({"lm_head.weight", {c.vocab_size, H}});
  return out;
}

// initializer_range 0: the test init above; > 0: LLaMA's training init (below).
torch::Tensor draw(const PlannedTensor& p, uint64_t seed, size_t index, torch::ScalarType type,
                   double initializer_range = 0) {
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed * 1000003ULL + index);
  torch::Tensor t = torch::empty(p.shape, torch::kFloat32);
  if (p.norm && initializer_range > 0) t.fill_(1.0);
  else if (p.norm) t.normal_(1.0, 0.1, gen);
  else if (initializer_range > 0) t.normal_(0.0, initializer_range, gen);
  else t.normal_(0.0, 1.0 / std::sqrt(double(p.shape.back())), gen);
  return t.to(type).contiguous();
}

// Every planned tensor drawn in float32, by name.
std::map<std::string, torch::Tensor> planned_weights(const LlamaConfig& c, uint64_t seed, double initializer_range) {
  const std::vector<PlannedTensor> plan = plan_tensors(c);
  std::map<std::string, torch::Tensor> out;
  for (size_t i = 0; i < plan.size(); ++i) out[plan[i].name] = draw(plan[i], seed, i, torch::kFloat32, initializer_range);
  return out;
}

const char* hf_dtype_name(DType d) {
  switch (d) {
    case DType::F32: return "float32";
    case DType::BF16: return "bfloat16";
    case DType::F16: return "float16";
    default: throw bad_input(std::string("random LLaMA weights must be F32, BF16 or F16, not ") + dtype_name(d));
  }
}

std::string shard_name(size_t k, size_t n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "model-%05zu-of-%05zu.safetensors", k + 1, n);
  return buf;
}

}  // namespace

std::map<std::string, torch::Tensor> random_llama_weights(const LlamaConfig& c, uint64_t seed) {
  validate_llama_config(c, "random_llama_weights");
  return planned_weights(c, seed, 0);
}

std::map<std::string, torch::Tensor> llama_training_init(const LlamaConfig& c, uint64_t seed, double initializer_range) {
  validate_llama_config(c, "llama_training_init");
  if (!(initializer_range > 0)) throw internal_error("llama_training_init: initializer_range must be positive");
  return planned_weights(c, seed, initializer_range);
}

void write_random_llama(const std::string& dir, const LlamaConfig& config, uint64_t seed, DType dtype,
                        uint64_t shard_bytes) {
  LlamaConfig c = config;
  c.torch_dtype = hf_dtype_name(dtype);
  validate_llama_config(c, "write_random_llama");
  const auto type = torch_dtype_of(dtype);
  const std::vector<PlannedTensor> plan = plan_tensors(c);
  // Greedy split into shards of at most shard_bytes (a tensor larger than that gets its own).
  std::vector<size_t> shard_of(plan.size(), 0);
  size_t shards = 1;
  uint64_t used = 0, total = 0;
  for (size_t i = 0; i < plan.size(); ++i) {
    uint64_t bytes = dtype_size(dtype);
    for (int64_t s : plan[i].shape) bytes *= uint64_t(s);
    total += bytes;
    if (shard_bytes > 0 && used > 0 && used + bytes > shard_bytes) ++shards, used = 0;
    used += bytes;
    shard_of[i] = shards - 1;
  }
  make_dirs(dir);
  Json weight_map = Json::object();
  for (size_t k = 0; k < shards; ++k) {
    const std::string file = shards == 1 ? "model.safetensors" : shard_name(k, shards);
    std::vector<torch::Tensor> keep;
    SafetensorsWriter writer;
    for (size_t i = 0; i < plan.size(); ++i) {
      if (shard_of[i] != k) continue;
      keep.push_back(draw(plan[i], seed, i, type));
      writer.add(plan[i].name, dtype, plan[i].shape, keep.back().data_ptr(), keep.back().nbytes());
      weight_map[plan[i].name] = file;
    }
    writer.write(dir + "/" + file);
  }
  if (shards > 1) {
    Json index = Json::object();
    index["metadata"]["total_size"] = int64_t(total);
    index["weight_map"] = weight_map;
    write_file_atomically(dir + "/model.safetensors.index.json", index.dump(2) + "\n");
  }
  write_file_atomically(dir + "/config.json", llama_config_json(c));
}

}  // namespace mg
