// LlamaModel: construction from named HF tensors, full and cached forward, LoRA wiring.
#include <cmath>

#include "core/error.h"
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

std::string shape_str(at::IntArrayRef s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

// Module path of a projection inside a decoder layer (HF naming).
std::string projection_path(const std::string& target) {
  const bool attn = target == "q_proj" || target == "k_proj" || target == "v_proj" || target == "o_proj";
  return (attn ? "self_attn." : "mlp.") + target;
}

// Takes `name` from `w` (erasing it, so leftovers can be reported) and checks its shape.
torch::Tensor take(std::map<std::string, torch::Tensor>& w, const std::string& name,
                   std::vector<int64_t> shape, const std::string& source) {
  auto it = w.find(name);
  if (it == w.end()) throw bad_input("missing tensor " + name).file(source).hint("incomplete or not a LLaMA checkpoint");
  torch::Tensor t = it->second;
  w.erase(it);
  if (t.sizes() != at::IntArrayRef(shape))
    throw bad_input("tensor " + name + " has shape " + shape_str(t.sizes()) + " but config.json implies " +
                    shape_str(shape)).file(source).field(name).hint("config.json does not match the weights");
  if (!t.is_floating_point()) throw bad_input("tensor " + name + " is not floating point").file(source).field(name);
  return t;
}

torch::Tensor rotate_half(const torch::Tensor& x) {
  const int64_t h = x.size(-1) / 2;
  return torch::cat({-x.narrow(-1, h, h), x.narrow(-1, 0, h)}, -1);
}

}  // namespace

const std::vector<std::string>& lora_target_names() {
  static const std::vector<std::string> names = {"q_proj", "k_proj", "v_proj", "o_proj",
                                                 "gate_proj", "up_proj", "down_proj"};
  return names;
}

LlamaModel::LlamaModel(const LlamaConfig& c, const std::map<std::string, torch::Tensor>& weights,
                       torch::ScalarType compute, const std::string& source)
    : config_(c), compute_(compute) {
  validate_llama_config(c, source);
  std::map<std::string, torch::Tensor> w = weights;
  const int64_t H = c.hidden_size, I = c.intermediate_size, hd = c.head_dim;
  const int64_t q = c.num_attention_heads * hd, kv = c.num_key_value_heads * hd;
  const std::map<std::string, std::vector<int64_t>> shapes = {
      {"q_proj", {q, H}}, {"k_proj", {kv, H}}, {"v_proj", {kv, H}}, {"o_proj", {H, q}},
      {"gate_proj", {I, H}}, {"up_proj", {I, H}}, {"down_proj", {H, I}}};
  embed_ = take(w, "model.embed_tokens.weight", {c.vocab_size, H}, source);
  for (int64_t l = 0; l < c.num_hidden_layers; ++l) {
    const std::string p = "model.layers." + std::to_string(l) + ".";
    Layer layer;
    layer.input_norm = take(w, p + "input_layernorm.weight", {H}, source);
    layer.post_norm = take(w, p + "post_attention_layernorm.weight", {H}, source);
    for (const auto& t : lora_target_names()) {
      auto lin = std::make_shared<AdaptedLinear>(take(w, p + projection_path(t) + ".weight", shapes.at(t), source));
      layer.proj[t] = register_module("layer" + std::to_string(l) + "_" + t, lin);
    }
    w.erase(p + "self_attn.rotary_emb.inv_freq");  // old conversions store it; recomputed
    layers_.push_back(std::move(layer));
  }
  final_norm_ = take(w, "model.norm.weight", {H}, source);
  head_ = c.tie_word_embeddings ? embed_ : take(w, "lm_head.weight", {c.vocab_size, H}, source);
  if (c.tie_word_embeddings) w.erase("lm_head.weight");  // some tied exports repeat it
  if (!w.empty())
    throw bad_input("unexpected tensor " + w.begin()->first + " (" + std::to_string(w.size()) + " unused in all)")
        .file(source).hint("not a plain LlamaForCausalLM checkpoint, or config.json has too few layers");
  inv_freq_ = torch::pow(c.rope_theta, -torch::arange(0, hd, 2, torch::kFloat64) / double(hd))
                  .to(torch::kFloat32).to(embed_.device());
}

torch::Tensor LlamaModel::embed_rows(const torch::Tensor& tokens) const {
  if (tokens.dim() != 2 || tokens.scalar_type() != torch::kInt64)
    throw bad_input("tokens must be a (B,T) int64 tensor, got " + shape_str(tokens.sizes()));
  const auto lo = tokens.min().item<int64_t>(), hi = tokens.max().item<int64_t>();
  if (lo < 0 || hi >= config_.vocab_size)
    throw bad_input("token id " + std::to_string(lo < 0 ? lo : hi) + " outside the vocabulary [0, " +
                    std::to_string(config_.vocab_size) + ")");
  return torch::embedding(embed_, tokens.to(embed_.device())).to(compute_);
}

// Reductions (norm, softmax) run in float32, or float64 when computing in float64.
static torch::ScalarType wide_type(torch::ScalarType t) {
  return t == torch::kFloat64 ? torch::kFloat64 : torch::kFloat32;
}

torch::Tensor LlamaModel::rms_norm(const torch::Tensor& x, const torch::Tensor& w) const {
  torch::Tensor xf = x.to(wide_type(x.scalar_type()));
  torch::Tensor y = xf * torch::rsqrt(xf.pow(2).mean(-1, true) + config_.rms_norm_eps);
  return w.to(x.scalar_type()) * y.to(x.scalar_type());
}

// positions (B,T) int64 on the model's device -> cos, sin (B,1,T,hd) in the compute dtype.
std::pair<torch::Tensor, torch::Tensor> LlamaModel::rope_tables(const torch::Tensor& positions) const {
  torch::Tensor freqs = positions.to(torch::kFloat32).unsqueeze(-1) * inv_freq_;  // (B,T,hd/2)
  torch::Tensor emb = torch::cat({freqs, freqs}, -1).unsqueeze(1);                 // (B,1,T,hd)
  return {emb.cos().to(compute_), emb.sin().to(compute_)};
}

// One decoder layer. mask (B,1,1,T,S) additive; cache/write_pos only when decoding.
torch::Tensor LlamaModel::block(int64_t l, const torch::Tensor& x, const torch::Tensor& cos,
                                const torch::Tensor& sin, const torch::Tensor& mask, KvCache* cache,
                                const torch::Tensor& write_pos) {
  Layer& L = layers_[l];
  const int64_t B = x.size(0), T = x.size(1), hd = config_.head_dim;
  const int64_t nH = config_.num_attention_heads, nKV = config_.num_key_value_heads;
  torch::Tensor h = rms_norm(x, L.input_norm);
  torch::Tensor q = L.proj["q_proj"]->forward(h).view({B, T, nH, hd}).transpose(1, 2);   // (B,nH,T,hd)
  torch::Tensor k = L.proj["k_proj"]->forward(h).view({B, T, nKV, hd}).transpose(1, 2);  // (B,nKV,T,hd)
  torch::Tensor v = L.proj["v_proj"]->forward(h).view({B, T, nKV, hd}).transpose(1, 2);  // (B,nKV,T,hd)
  q = q * cos + rotate_half(q) * sin;
  k = k * cos + rotate_half(k) * sin;
  if (cache) {
    const int64_t S = mask.size(-1);
    torch::Tensor idx = write_pos.view({B, 1, T, 1}).expand({B, nKV, T, hd});
    cache->k[l].scatter_(2, idx, k);
    cache->v[l].scatter_(2, idx, v);
    k = cache->k[l].narrow(2, 0, S);
    v = cache->v[l].narrow(2, 0, S);
  }
  // Grouped-query attention without copying K/V: the g query heads of a KV head are
  // stacked along the rows, (B, nKV, g*T, hd), so query head h uses KV head h / g as HF's
  // repeat_kv, and each product is one 4-D batched matmul (B*nKV matrices).
  const int64_t g = nH / nKV, S = k.size(2);
  torch::Tensor qg = q.reshape({B, nKV, g * T, hd});
  torch::Tensor scores = torch::matmul(qg, k.transpose(-1, -2)).mul(1.0 / std::sqrt(double(hd)));
  scores = scores.view({B, nKV, g, T, S}) + mask;                              // (B,nKV,g,T,S)
  torch::Tensor p = torch::softmax(scores, -1, wide_type(compute_)).to(compute_);
  torch::Tensor att = torch::matmul(p.view({B, nKV, g * T, S}), v).view({B, nH, T, hd});  // (B,nH,T,hd)
  torch::Tensor o = L.proj["o_proj"]->forward(att.transpose(1, 2).reshape({B, T, nH * hd}));
  torch::Tensor x1 = x + o;
  torch::Tensor h2 = rms_norm(x1, L.post_norm);
  torch::Tensor mlp = L.proj["down_proj"]->forward(
      torch::silu(L.proj["gate_proj"]->forward(h2)) * L.proj["up_proj"]->forward(h2));
  return x1 + mlp;
}

torch::Tensor LlamaModel::forward_hidden(const torch::Tensor& tokens, const torch::Tensor& lengths) {
  torch::Tensor x = embed_rows(tokens);
  const int64_t B = x.size(0), T = x.size(1);
  const auto dev = x.device();
  torch::Tensor len = lengths.defined() ? lengths.to(torch::kInt64).cpu() : torch::full({B}, T, torch::kInt64);
  if (len.dim() != 1 || len.size(0) != B || len.min().item<int64_t>() < 1 || len.max().item<int64_t>() > T)
    throw bad_input("lengths must be (B) with values in [1, T]");
  torch::Tensor ar = torch::arange(T, torch::dtype(torch::kInt64).device(dev));
  // key j visible to query i of row b iff j <= i and j < len[b]
  torch::Tensor allowed = ar.view({1, T, 1}).ge(ar.view({1, 1, T})) &
                          ar.view({1, 1, T}).lt(len.to(dev).view({B, 1, 1}));            // (B,T,T)
  torch::Tensor mask = torch::zeros({B, T, T}, torch::dtype(compute_).device(dev))
                           .masked_fill(allowed.logical_not(), -INFINITY).view({B, 1, 1, T, T});
  auto [cos, sin] = rope_tables(ar.view({1, T}).expand({B, T}));
  const bool checkpoint = checkpointing_ && torch::GradMode::is_enabled();
  // A Function's output records a backward only when an input needs a gradient: the
  // frozen embedding's rows are made to, or no layer's LoRA would get one.
  if (checkpoint && !x.requires_grad()) x = x.detach().requires_grad_(true);
  for (int64_t l = 0; l < int64_t(layers_.size()); ++l)
    x = checkpoint ? checkpointed_block(l, x, cos, sin, mask) : block(l, x, cos, sin, mask, nullptr, {});
  return rms_norm(x, final_norm_);
}

torch::Tensor LlamaModel::lm_head(const torch::Tensor& hidden) {
  const torch::Tensor& w = head_.scalar_type() == hidden.scalar_type() ? head_ : head_.to(hidden.scalar_type());
  // float32 logits (float64 when computing in float64: keeps gradient checks exact)
  return frozen_linear(hidden, w).to(compute_ == torch::kFloat64 ? torch::kFloat64 : torch::kFloat32);
}

torch::Tensor LlamaModel::forward(const torch::Tensor& tokens, const torch::Tensor& lengths) {
  return lm_head(forward_hidden(tokens, lengths));
}

KvCache LlamaModel::new_cache(int64_t batch, int64_t max_tokens) const {
  if (batch < 1 || max_tokens < 1) throw bad_input("KV cache needs batch >= 1 and max_tokens >= 1");
  KvCache c;
  const auto opts = torch::dtype(compute_).device(embed_.device());
  for (size_t l = 0; l < layers_.size(); ++l) {
    c.k.push_back(torch::zeros({batch, config_.num_key_value_heads, max_tokens, config_.head_dim}, opts));
    c.v.push_back(torch::zeros({batch, config_.num_key_value_heads, max_tokens, config_.head_dim}, opts));
  }
  c.lengths = torch::zeros({batch}, torch::kInt64);
  return c;
}

torch::Tensor LlamaModel::forward_cached(const torch::Tensor& tokens, KvCache& cache, const torch::Tensor& counts) {
  torch::Tensor x = embed_rows(tokens);
  const int64_t B = x.size(0), t = x.size(1);
  const auto dev = x.device();
  if (cache.k.size() != layers_.size() || cache.lengths.size(0) != B)
    throw bad_input("KV cache was made for another batch size or model");
  torch::Tensor cnt = counts.defined() ? counts.to(torch::kInt64).cpu() : torch::full({B}, t, torch::kInt64);
  if (cnt.size(0) != B || cnt.min().item<int64_t>() < 0 || cnt.max().item<int64_t>() > t)
    throw bad_input("counts must be (B) with values in [0, t]");
  const int64_t need = cache.lengths.max().item<int64_t>() + t;
  if (need > cache.capacity())
    throw bad_input("KV cache full: " + std::to_string(need) + " positions needed, capacity " +
                    std::to_string(cache.capacity())).hint("raise max_tokens of new_cache()");
  torch::Tensor pos = (cache.lengths.view({B, 1}) + torch::arange(t, torch::kInt64).view({1, t})).to(dev);  // (B,t)
  torch::Tensor keys = torch::arange(need, torch::dtype(torch::kInt64).device(dev));
  torch::Tensor allowed = keys.view({1, 1, need}).le(pos.unsqueeze(-1));  // (B,t,S): key j <= own position
  torch::Tensor mask = torch::zeros({B, t, need}, torch::dtype(compute_).device(dev))
                           .masked_fill(allowed.logical_not(), -INFINITY).view({B, 1, 1, t, need});
  auto [cos, sin] = rope_tables(pos);
  for (int64_t l = 0; l < int64_t(layers_.size()); ++l) x = block(l, x, cos, sin, mask, &cache, pos);
  cache.lengths = cache.lengths + cnt;
  return lm_head(rms_norm(x, final_norm_));
}

void LlamaModel::add_lora(const LoraOptions& lora) {
  if (has_lora()) throw internal_error("the model already has LoRA adapters");
  if (lora.rank < 1) throw bad_input("rank must be >= 1").field("lora.rank");
  if (lora.dropout < 0 || lora.dropout >= 1) throw bad_input("dropout must be in [0, 1)").field("lora.dropout");
  if (lora.targets.empty()) throw bad_input("no LoRA targets").field("lora.targets");
  for (const auto& t : lora.targets)
    if (std::find(lora_target_names().begin(), lora_target_names().end(), t) == lora_target_names().end())
      throw bad_input("unknown LoRA target '" + t + "'").field("lora.targets")
          .hint("one of q_proj, k_proj, v_proj, o_proj, gate_proj, up_proj, down_proj");
  const auto dtype = compute_ == torch::kFloat64 ? torch::kFloat64 : torch::kFloat32;
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(uint64_t(lora.init_seed));
  for (const auto& t : lora_target_names()) {  // fixed order: init independent of list order
    if (std::find(lora.targets.begin(), lora.targets.end(), t) == lora.targets.end()) continue;
    lora_targets_.push_back(t);
  }
  for (auto& layer : layers_)
    for (const auto& t : lora_targets_) layer.proj[t]->add_lora(lora.rank, lora.alpha, lora.dropout, dtype, gen);
}

int64_t LlamaModel::lora_rank() const {
  return has_lora() ? layers_[0].proj.at(lora_targets_[0])->lora_a_.size(0) : 0;
}

std::vector<std::pair<std::string, torch::Tensor>> LlamaModel::lora_parameters() {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (size_t l = 0; l < layers_.size(); ++l)
    for (const auto& t : lora_targets_) {
      const std::string p = "base_model.model.model.layers." + std::to_string(l) + "." + projection_path(t);
      out.emplace_back(p + ".lora_A.weight", layers_[l].proj[t]->lora_a_);
      out.emplace_back(p + ".lora_B.weight", layers_[l].proj[t]->lora_b_);
    }
  return out;
}

int64_t LlamaModel::trainable_parameter_count() const {
  int64_t n = 0;
  for (const auto& p : parameters())
    if (p.requires_grad()) n += p.numel();
  return n;
}

void LlamaModel::set_lora_alpha(double alpha) {
  for (auto& layer : layers_)
    for (const auto& t : lora_targets_) layer.proj[t]->set_alpha(alpha);
}

void LlamaModel::merge_lora() {
  for (auto& layer : layers_)
    for (auto& [name, p] : layer.proj) p->merge();
}

void LlamaModel::unmerge_lora() {
  for (auto& layer : layers_)
    for (auto& [name, p] : layer.proj) p->unmerge();
}

std::vector<std::pair<std::string, torch::Tensor>> LlamaModel::base_parameters() const {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  out.emplace_back("model.embed_tokens.weight", embed_);
  for (size_t l = 0; l < layers_.size(); ++l) {
    const std::string p = "model.layers." + std::to_string(l) + ".";
    out.emplace_back(p + "input_layernorm.weight", layers_[l].input_norm);
    for (const auto& t : lora_target_names()) out.emplace_back(p + projection_path(t) + ".weight", layers_[l].proj.at(t)->weight_);
    out.emplace_back(p + "post_attention_layernorm.weight", layers_[l].post_norm);
  }
  out.emplace_back("model.norm.weight", final_norm_);
  if (!config_.tie_word_embeddings) out.emplace_back("lm_head.weight", head_);
  return out;
}

void LlamaModel::set_base_trainable(bool on) {
  for (auto& [name, t] : base_parameters()) {
    if (on && t.scalar_type() != torch::kFloat32)
      throw bad_input("full-parameter training needs float32 weights; " + name + " is " +
                      std::string(c10::toString(t.scalar_type())));
    torch::Tensor w(t);
    if (on) {
      // A loaded base is a read-only mapping of its file: give every tensor storage of
      // its own before an optimizer writes to it (set_ swaps the storage under every
      // handle the model holds).
      torch::NoGradGuard no_grad;
      w.set_(w.clone());
    }
    w.set_requires_grad(on);
  }
}

void LlamaModel::quantize_projections_int8(const std::function<void(const torch::Tensor&)>& done_with) {
  torch::NoGradGuard no_grad;
  for (auto& layer : layers_) {
    for (auto& [name, p] : layer.proj) {
      const torch::Tensor original = p->weight_;
      p->quantize_int8();
      if (done_with && !p->weight_.is_same(original)) done_with(original);
    }
    layer.input_norm = layer.input_norm.clone();
    layer.post_norm = layer.post_norm.clone();
  }
  const bool tied = head_.is_same(embed_);
  embed_ = embed_.clone();
  head_ = tied ? embed_ : head_.clone();
  final_norm_ = final_norm_.clone();
}

std::vector<std::pair<std::string, torch::Tensor>> LlamaModel::export_weights(
    const std::function<bool(const std::string&)>& wanted) const {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  auto add = [&](const std::string& name, const std::function<torch::Tensor()>& weight) {
    if (!wanted || wanted(name)) out.emplace_back(name, weight());
  };
  add("model.embed_tokens.weight", [&] { return embed_; });
  for (size_t l = 0; l < layers_.size(); ++l) {
    const std::string p = "model.layers." + std::to_string(l) + ".";
    const Layer& layer = layers_[l];
    add(p + "input_layernorm.weight", [&] { return layer.input_norm; });
    for (const auto& t : lora_target_names())
      add(p + projection_path(t) + ".weight", [&] { return layer.proj.at(t)->effective_weight(); });
    add(p + "post_attention_layernorm.weight", [&] { return layer.post_norm; });
  }
  add("model.norm.weight", [&] { return final_norm_; });
  if (!config_.tie_word_embeddings) add("lm_head.weight", [&] { return head_; });
  return out;
}

}  // namespace mg
