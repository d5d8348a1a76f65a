// PEFT adapter export/import and merged HF export (docs/formats.md#peft-adapter, #hugging-face-model-folder).
#include <algorithm>
#include <set>

#include <spdlog/spdlog.h>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "trainer/llama/peft_adapter.h"

namespace mg {
namespace {

constexpr const char* kConfigFile = "adapter_config.json";
constexpr const char* kWeightsFile = "adapter_model.safetensors";

// Contiguous CPU copies kept alive until the writer has written them.
void add_tensors(SafetensorsWriter& w, std::vector<torch::Tensor>& keep,
                 const std::vector<std::pair<std::string, torch::Tensor>>& named, torch::ScalarType type) {
  for (const auto& [name, t] : named) {
    keep.push_back(t.detach().to(torch::kCPU, type).contiguous());
    const torch::Tensor& c = keep.back();
    w.add(name, safetensors_dtype_of(type), c.sizes().vec(), c.data_ptr(), c.nbytes());
  }
}

std::string adapter_config_json(const LoraOptions& lora, const std::string& base) {
  Json j = Json::object();
  j["peft_type"] = "LORA";
  j["task_type"] = "CAUSAL_LM";
  j["base_model_name_or_path"] = base;
  j["r"] = lora.rank;
  j["lora_alpha"] = lora.alpha;
  j["lora_dropout"] = lora.dropout;
  for (const auto& t : lora.targets) j["target_modules"].push_back(t);
  j["bias"] = "none";
  j["fan_in_fan_out"] = false;
  j["inference_mode"] = true;
  j["init_lora_weights"] = true;
  for (const char* k : {"modules_to_save", "layers_to_transform", "layers_pattern", "revision"}) j[k] = nullptr;
  return j.dump(2) + "\n";
}

// Rejects adapter features this loader does not implement (instead of ignoring them).
void check_supported(const Json& j, const std::string& path) {
  auto is_set = [&](const char* k) {
    if (!j.contains(k)) return false;
    const Json& v = j.at(k);
    return !(v.is_null() || (v.is_bool() && !v.as_bool()) || (v.is_object() && v.size() == 0) ||
             (v.is_array() && v.size() == 0));
  };
  if (!j.contains("peft_type") || !j.at("peft_type").is_string() || j.at("peft_type").as_string() != "LORA")
    throw bad_input("peft_type must be \"LORA\"").file(path).field("peft_type");
  if (j.contains("bias") && (!j.at("bias").is_string() || j.at("bias").as_string() != "none"))
    throw bad_input("only bias \"none\" is supported").file(path).field("bias");
  for (const char* k : {"fan_in_fan_out", "use_dora", "use_rslora", "rank_pattern", "alpha_pattern",
                        "layers_to_transform", "modules_to_save"})
    if (is_set(k)) throw bad_input("not supported by this loader").file(path).field(k);
}

LoraOptions read_adapter_config(const std::string& path) {
  const Json j = Json::parse(read_file(path), path);
  if (!j.is_object()) throw bad_input("expected a JSON object").file(path);
  check_supported(j, path);
  LoraOptions o;
  if (!j.contains("r") || !j.at("r").is_integer() || j.at("r").as_int() < 1)
    throw bad_input("expected a positive integer").file(path).field("r");
  o.rank = j.at("r").as_int();
  o.alpha = j.contains("lora_alpha") ? j.at("lora_alpha").as_double("lora_alpha") : 8.0;  // PEFT's default
  o.dropout = j.contains("lora_dropout") ? j.at("lora_dropout").as_double("lora_dropout") : 0.0;
  if (!j.contains("target_modules") || !j.at("target_modules").is_array())
    throw bad_input("expected a list of module names").file(path).field("target_modules")
        .hint("regex target_modules are not supported");
  o.targets.clear();
  for (const Json& t : j.at("target_modules").as_array()) o.targets.push_back(t.as_string("target_modules"));
  return o;
}

// PEFT inserts the adapter name on load ("lora_A.default.weight"); accept both spellings.
std::string strip_adapter_name(std::string name) {
  for (const char* ab : {".lora_A.default.weight", ".lora_B.default.weight"}) {
    const std::string s(ab);
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return name.substr(0, name.size() - s.size()) + s.substr(0, 7) + ".weight";
  }
  return name;
}

}  // namespace

void save_peft_adapter(const std::string& dir, LlamaModel& model, const LoraOptions& lora,
                       const std::string& base_model_name) {
  if (!model.has_lora()) throw internal_error("save_peft_adapter: the model has no LoRA adapters");
  std::set<std::string> wanted(lora.targets.begin(), lora.targets.end());
  std::set<std::string> have(model.lora_targets().begin(), model.lora_targets().end());
  if (wanted != have || lora.rank != model.lora_rank())
    throw internal_error("save_peft_adapter: options do not describe the model's adapters");
  LoraOptions ordered = lora;
  ordered.targets = model.lora_targets();
  make_dirs(dir);
  SafetensorsWriter w;
  std::vector<torch::Tensor> keep;
  add_tensors(w, keep, model.lora_parameters(), torch::kFloat32);
  w.write(dir + "/" + kWeightsFile);
  write_file_atomically(dir + "/" + kConfigFile, adapter_config_json(ordered, base_model_name));  // last: marks complete
}

LoraOptions load_peft_adapter(const std::string& dir, LlamaModel& model) {
  const std::string cfg_path = dir + "/" + kConfigFile, st_path = dir + "/" + kWeightsFile;
  LoraOptions o = read_adapter_config(cfg_path);
  if (!model.has_lora()) {
    model.add_lora(o);
  } else {
    std::set<std::string> a(o.targets.begin(), o.targets.end()), b(model.lora_targets().begin(), model.lora_targets().end());
    if (a != b || o.rank != model.lora_rank())
      throw bad_input("adapter (r " + std::to_string(o.rank) + ") does not match the model's LoRA (r " +
                      std::to_string(model.lora_rank()) + ", other targets?)").file(cfg_path).field("target_modules");
  }
  auto file = SafetensorsFile::open(st_path);
  std::map<std::string, const TensorView*> by_name;
  for (const TensorView& v : file->tensors())
    if (!by_name.emplace(strip_adapter_name(v.name), &v).second)
      throw bad_input("tensor given twice (with and without .default)").file(st_path).field(v.name);
  torch::NoGradGuard no_grad;
  for (auto& [name, param] : model.lora_parameters()) {
    auto it = by_name.find(name);
    if (it == by_name.end()) throw bad_input("missing adapter tensor " + name).file(st_path);
    const TensorView& v = *it->second;
    if (at::IntArrayRef(v.shape) != param.sizes())
      throw bad_input("adapter tensor has shape " + c10::str(at::IntArrayRef(v.shape)) + ", the model expects " +
                      c10::str(param.sizes())).file(st_path).field(v.name);
    torch::Tensor src = torch::from_blob(const_cast<uint8_t*>(v.data), v.shape,
                                         torch::dtype(torch_dtype_of(v.dtype)));
    param.copy_(src.clone().to(param.device(), param.scalar_type()));
    by_name.erase(it);
  }
  if (!by_name.empty())
    throw bad_input("adapter tensor " + by_name.begin()->second->name + " matches no LoRA parameter of the model (" +
                    std::to_string(by_name.size()) + " unused)").file(st_path)
        .hint("strict accounting: the adapter was made for another model or layout");
  model.set_lora_alpha(o.alpha);
  std::string targets;
  for (const auto& t : o.targets) targets += (targets.empty() ? "" : ",") + t;
  spdlog::info("{}: loaded PEFT adapter r {} alpha {} on {}", dir, o.rank, o.alpha, targets);
  return o;
}

void save_merged(const std::string& dir, const LlamaModel& model, const MergedLayout& layout) {
  const auto type = torch_dtype_of(layout.dtype);
  if (type != torch::kFloat32 && type != torch::kBFloat16 && type != torch::kFloat16)
    throw bad_input(std::string("merged weights must be F32, BF16 or F16, not ") + dtype_name(layout.dtype));
  LlamaConfig c = model.config();
  c.torch_dtype = type == torch::kFloat32 ? "float32" : type == torch::kBFloat16 ? "bfloat16" : "float16";
  // Every tensor's file, checked before anything is computed.
  std::map<std::string, std::string> file_of;
  model.export_weights([&](const std::string& name) {
    if (layout.shard_of.empty()) {
      file_of[name] = "model.safetensors";
    } else {
      auto it = layout.shard_of.find(name);
      if (it == layout.shard_of.end()) throw internal_error("save_merged: no shard for tensor " + name);
      file_of[name] = it->second;
    }
    return false;
  });
  std::set<std::string> files;
  for (const auto& [name, file] : file_of) files.insert(file);
  make_dirs(dir);
  Json weight_map = Json::object();
  int64_t total = 0;
  for (const std::string& file : files) {
    SafetensorsWriter w;
    for (const auto& [k, v] : layout.metadata) w.set_metadata(k, v);
    std::vector<torch::Tensor> keep;
    add_tensors(w, keep, model.export_weights([&](const std::string& n) { return file_of.at(n) == file; }), type);
    for (const auto& t : keep) total += int64_t(t.nbytes());
    w.write(dir + "/" + file);
  }
  if (!layout.shard_of.empty()) {
    for (const auto& [name, file] : file_of) weight_map[name] = file;
    Json index = Json::object();
    index["metadata"]["total_size"] = total;
    index["weight_map"] = weight_map;
    write_file_atomically(dir + "/model.safetensors.index.json", index.dump(2) + "\n");
  }
  write_file_atomically(dir + "/config.json", llama_config_json(c));
}

}  // namespace mg
