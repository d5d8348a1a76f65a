// config.json <-> LlamaConfig, and parameter-count arithmetic (no tensors).
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "trainer/llama/llama.h"

namespace mg {
namespace {

int64_t required_int(const Json& j, const std::string& key, const std::string& path) {
  if (!j.contains(key))
    throw bad_input("missing required key").file(path).field(key).hint("not a Hugging Face LLaMA config?");
  const Json& v = j.at(key);
  if (!v.is_integer()) throw bad_input("expected an integer").file(path).field(key);
  return v.as_int(key);
}

int64_t optional_int(const Json& j, const std::string& key, int64_t dflt, const std::string& path) {
  if (!j.contains(key) || j.at(key).is_null()) return dflt;
  if (!j.at(key).is_integer()) throw bad_input("expected an integer").file(path).field(key);
  return j.at(key).as_int(key);
}

double optional_num(const Json& j, const std::string& key, double dflt, const std::string& path) {
  if (!j.contains(key) || j.at(key).is_null()) return dflt;
  if (!j.at(key).is_number()) throw bad_input("expected a number").file(path).field(key);
  return j.at(key).as_double(key);
}

// rope_theta at the top level, or nested under rope_parameters (newer transformers).
double read_rope_theta(const Json& j, const std::string& path) {
  if (j.contains("rope_parameters") && j.at("rope_parameters").is_object()) {
    const Json& rp = j.at("rope_parameters");
    if (rp.contains("rope_type") && rp.at("rope_type").is_string() &&
        rp.at("rope_type").as_string() != "default")
      throw bad_input("rope_type '" + rp.at("rope_type").as_string() + "' is not supported (only default RoPE)")
          .file(path).field("rope_parameters.rope_type");
    if (rp.contains("rope_theta")) return optional_num(rp, "rope_theta", 10000.0, path);
  }
  return optional_num(j, "rope_theta", 10000.0, path);
}

void check_unsupported(const Json& j, const std::string& path) {
  if (j.contains("rope_scaling") && !j.at("rope_scaling").is_null())
    throw bad_input("rope_scaling is not supported").file(path).field("rope_scaling");
  if (j.contains("hidden_act") && (!j.at("hidden_act").is_string() || j.at("hidden_act").as_string() != "silu"))
    throw bad_input("only hidden_act \"silu\" is supported").file(path).field("hidden_act");
  for (const char* k : {"attention_bias", "mlp_bias"})
    if (j.contains(k) && j.at(k).is_bool() && j.at(k).as_bool())
      throw bad_input("biases are not supported (LLaMA has none)").file(path).field(k);
  if (j.contains("model_type") && j.at("model_type").is_string() && j.at("model_type").as_string() != "llama")
    throw bad_input("model_type '" + j.at("model_type").as_string() + "' is not llama").file(path).field("model_type");
}

}  // namespace

void validate_llama_config(const LlamaConfig& c, const std::string& source) {
  auto need = [&](bool ok, const char* field, const std::string& msg) {
    if (!ok) throw bad_input(msg).file(source).field(field);
  };
  need(c.hidden_size > 0, "hidden_size", "must be positive");
  need(c.intermediate_size > 0, "intermediate_size", "must be positive");
  need(c.num_hidden_layers > 0, "num_hidden_layers", "must be positive");
  need(c.num_attention_heads > 0, "num_attention_heads", "must be positive");
  need(c.num_key_value_heads > 0 && c.num_attention_heads % c.num_key_value_heads == 0,
       "num_key_value_heads", "must be positive and divide num_attention_heads");
  need(c.head_dim > 0 && c.head_dim % 2 == 0, "head_dim", "must be positive and even (rotary pairs)");
  need(c.vocab_size > 0, "vocab_size", "must be positive");
  need(c.max_position_embeddings > 0, "max_position_embeddings", "must be positive");
  need(c.rms_norm_eps > 0 && std::isfinite(c.rms_norm_eps), "rms_norm_eps", "must be a positive number");
  need(c.rope_theta > 1 && std::isfinite(c.rope_theta), "rope_theta", "must be a number > 1");
}

LlamaConfig read_llama_config(const std::string& dir) {
  const std::string path = dir + "/config.json";
  const Json j = Json::parse(read_file(path), path);
  if (!j.is_object()) throw bad_input("expected a JSON object").file(path);
  check_unsupported(j, path);
  LlamaConfig c;
  c.hidden_size = required_int(j, "hidden_size", path);
  c.intermediate_size = required_int(j, "intermediate_size", path);
  c.num_hidden_layers = required_int(j, "num_hidden_layers", path);
  c.num_attention_heads = required_int(j, "num_attention_heads", path);
  c.vocab_size = required_int(j, "vocab_size", path);
  c.num_key_value_heads = optional_int(j, "num_key_value_heads", c.num_attention_heads, path);
  c.head_dim = optional_int(j, "head_dim", c.num_attention_heads > 0 ? c.hidden_size / c.num_attention_heads : 0, path);
  c.max_position_embeddings = optional_int(j, "max_position_embeddings", 2048, path);
  c.rms_norm_eps = optional_num(j, "rms_norm_eps", 1e-6, path);
  c.rope_theta = read_rope_theta(j, path);
  c.bos_token_id = optional_int(j, "bos_token_id", 1, path);
  c.eos_token_id = optional_int(j, "eos_token_id", 2, path);
  if (j.contains("tie_word_embeddings") && !j.at("tie_word_embeddings").is_null()) {
    if (!j.at("tie_word_embeddings").is_bool()) throw bad_input("expected a boolean").file(path).field("tie_word_embeddings");
    c.tie_word_embeddings = j.at("tie_word_embeddings").as_bool();
  }
  if (j.contains("torch_dtype") && j.at("torch_dtype").is_string()) c.torch_dtype = j.at("torch_dtype").as_string();
  validate_llama_config(c, path);
  return c;
}

std::string llama_config_json(const LlamaConfig& c) {
  Json j = Json::object();
  j["architectures"].push_back("LlamaForCausalLM");
  j["model_type"] = "llama";
  j["hidden_act"] = "silu";
  j["attention_bias"] = false;
  j["hidden_size"] = c.hidden_size;
  j["intermediate_size"] = c.intermediate_size;
  j["num_hidden_layers"] = c.num_hidden_layers;
  j["num_attention_heads"] = c.num_attention_heads;
  j["num_key_value_heads"] = c.num_key_value_heads;
  j["head_dim"] = c.head_dim;
  j["vocab_size"] = c.vocab_size;
  j["max_position_embeddings"] = c.max_position_embeddings;
  j["rms_norm_eps"] = c.rms_norm_eps;
  j["rope_theta"] = c.rope_theta;
  j["rope_scaling"] = nullptr;
  j["tie_word_embeddings"] = c.tie_word_embeddings;
  j["bos_token_id"] = c.bos_token_id;
  j["eos_token_id"] = c.eos_token_id;
  j["torch_dtype"] = c.torch_dtype;
  return j.dump(2) + "\n";
}

namespace {
// (in, out) of a projection by its name.
std::pair<int64_t, int64_t> projection_shape(const LlamaConfig& c, const std::string& t) {
  const int64_t H = c.hidden_size, q = c.num_attention_heads * c.head_dim, kv = c.num_key_value_heads * c.head_dim;
  if (t == "q_proj") return {H, q};
  if (t == "k_proj" || t == "v_proj") return {H, kv};
  if (t == "o_proj") return {q, H};
  if (t == "gate_proj" || t == "up_proj") return {H, c.intermediate_size};
  if (t == "down_proj") return {c.intermediate_size, H};
  throw bad_input("unknown LoRA target '" + t + "'").field("lora.targets")
      .hint("one of q_proj, k_proj, v_proj, o_proj, gate_proj, up_proj, down_proj");
}
}  // namespace

int64_t lora_parameter_count(const LlamaConfig& c, const LoraOptions& lora) {
  int64_t per_layer = 0;
  for (const auto& t : lora.targets) {
    const auto [in, out] = projection_shape(c, t);
    per_layer += lora.rank * (in + out);
  }
  return per_layer * c.num_hidden_layers;
}

int64_t base_parameter_count(const LlamaConfig& c) {
  int64_t per_layer = 2 * c.hidden_size;  // two RMSNorm weights
  for (const char* t : {"q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"}) {
    const auto [in, out] = projection_shape(c, t);
    per_layer += in * out;
  }
  const int64_t embed = c.vocab_size * c.hidden_size;
  return embed * (c.tie_word_embeddings ? 1 : 2) + c.hidden_size + per_layer * c.num_hidden_layers;
}

}  // namespace mg
