// load_llama: HF folder -> LlamaModel. On CPU, tensors whose dtype is kept alias the
// memory-mapped safetensors (torch::from_blob with a deleter that keeps the WeightSet
// alive), so loading costs page-cache, not copies.
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <unistd.h>

#include <set>

#include "core/error.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/peft_adapter.h"
#include "trainer/runtime/device.h"

namespace mg {
namespace {

// "auto" -> nullopt (keep each tensor's own dtype).
c10::optional<torch::ScalarType> parse_dtype_option(const std::string& v, const char* field) {
  if (v == "auto") return c10::nullopt;
  if (v == "float32") return torch::kFloat32;
  if (v == "bfloat16") return torch::kBFloat16;
  if (v == "float16") return torch::kFloat16;
  if (v == "float64") return torch::kFloat64;
  throw bad_input("unknown dtype '" + v + "'").field(field).hint("auto, float32, bfloat16, float16 or float64");
}

// A torch tensor over a mapped safetensors view: zero copy when the pointer is aligned
// for its element type; otherwise (rare, hand-made files) a copy.
torch::Tensor wrap_view(const TensorView& v, const std::shared_ptr<WeightSet>& keep) {
  const auto type = torch_dtype_of(v.dtype);
  const auto opts = torch::TensorOptions().dtype(type);
  void* data = const_cast<uint8_t*>(v.data);
  if (reinterpret_cast<uintptr_t>(data) % dtype_size(v.dtype) != 0 || v.nbytes == 0)
    return torch::from_blob(data, v.shape, opts).clone();
  return torch::from_blob(data, v.shape, [keep](void*) {}, opts);
}

// A weight read from the mapping and no longer needed: its file pages leave this
// process's resident set (they stay in the page cache; the data is not changed). Only
// for tensors that alias the mapping: on other memory MADV_DONTNEED would zero it.
void release_mapped_pages(const torch::Tensor& t) {
  const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(t.data_ptr()) + page - 1) / page * page;
  const uintptr_t end = (reinterpret_cast<uintptr_t>(t.data_ptr()) + t.nbytes()) / page * page;
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
}

torch::ScalarType resolve_compute(const c10::optional<torch::ScalarType>& requested,
                                  torch::ScalarType weights, const torch::Device& dev) {
  if (requested) {
    if (*requested == torch::kFloat16 && dev.is_cpu())
      throw bad_input("float16 compute is not supported on CPU").field("model.compute_dtype");
    return *requested;
  }
  if (weights == torch::kFloat16 && dev.is_cpu()) return torch::kFloat32;
  // bf16 weights compute in bf16 where the CPU has bf16 arithmetic (2.8x float32's
  // tokens/s at 7B on AVX512-BF16, bench/README.md), else in float32
  if (weights == torch::kBFloat16 && dev.is_cpu() && !cpu_has_bf16_arithmetic()) return torch::kFloat32;
  return weights;
}

}  // namespace

torch::ScalarType torch_dtype_of(DType t) {
  switch (t) {
    case DType::F32: return torch::kFloat32;
    case DType::BF16: return torch::kBFloat16;
    case DType::F16: return torch::kFloat16;
    case DType::F64: return torch::kFloat64;
    case DType::I64: return torch::kInt64;
    case DType::I32: return torch::kInt32;
    default: throw bad_input(std::string("safetensors dtype ") + dtype_name(t) + " is not supported here");
  }
}

DType safetensors_dtype_of(torch::ScalarType t) {
  switch (t) {
    case torch::kFloat32: return DType::F32;
    case torch::kBFloat16: return DType::BF16;
    case torch::kFloat16: return DType::F16;
    case torch::kFloat64: return DType::F64;
    case torch::kInt64: return DType::I64;
    case torch::kInt32: return DType::I32;
    default: throw internal_error(std::string("no safetensors code for torch dtype ") + c10::toString(t));
  }
}

LoadedLlama load_llama(const std::string& hf_dir, const ModelOptions& m, const LoraOptions* lora,
                       const std::string& device) {
  LoadedLlama out;
  out.config = read_llama_config(hf_dir);
  const torch::Device dev = resolve_device(device);
  const bool int8 = m.weights_dtype == "int8";
  const auto storage = parse_dtype_option(int8 ? "auto" : m.weights_dtype, "model.weights_dtype");
  const auto compute_req = parse_dtype_option(m.compute_dtype, "model.compute_dtype");
  auto ws = std::make_shared<WeightSet>(WeightSet::open_dir(hf_dir));
  std::map<std::string, torch::Tensor> weights;
  std::set<const void*> mapped;  // data of the tensors that alias the mapping
  torch::ScalarType embed_type = torch::kFloat32;
  for (const std::string& name : ws->names()) {
    const TensorView& v = ws->get(name);
    torch::Tensor t = wrap_view(v, ws);
    if (t.data_ptr() == static_cast<const void*>(v.data)) mapped.insert(v.data);
    if (name == "model.embed_tokens.weight") embed_type = storage.value_or(t.scalar_type());
    if (storage && t.is_floating_point() && t.scalar_type() != *storage) t = t.to(dev, *storage);
    else if (!dev.is_cpu()) t = t.to(dev);
    weights.emplace(name, std::move(t));
  }
  const torch::ScalarType compute = resolve_compute(compute_req, embed_type, dev);
  out.model = std::make_shared<LlamaModel>(out.config, weights, compute, hf_dir);
  weights.clear();
  if (int8)  // then nothing aliases the mapping
    out.model->quantize_projections_int8([&](const torch::Tensor& w) {
      if (w.device().is_cpu() && mapped.count(w.data_ptr())) release_mapped_pages(w);
    });
  if (m.max_seq_len > out.config.max_position_embeddings)
    spdlog::warn("{}: model.max_seq_len {} exceeds max_position_embeddings {}", hf_dir, m.max_seq_len,
                 out.config.max_position_embeddings);
  if (lora) {
    if (lora->init_adapter.empty()) out.model->add_lora(*lora);
    else load_peft_adapter(lora->init_adapter, *out.model);
  }
  const int64_t base = base_parameter_count(out.config), trainable = out.model->trainable_parameter_count();
  spdlog::info("LLaMA {}: {} layers, H {}, {} base parameters ({}), compute {}, device {}; trainable (LoRA) {} = {:.3f}%",
               hf_dir, out.config.num_hidden_layers, out.config.hidden_size, base,
               int8 ? "int8 projections" : storage ? c10::toString(*storage) : "checkpoint dtype", c10::toString(compute), dev.str(),
               trainable, 100.0 * double(trainable) / double(base));
  return out;
}

}  // namespace mg
