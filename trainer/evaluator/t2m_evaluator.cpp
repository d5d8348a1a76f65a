#include "trainer/evaluator/t2m_evaluator.h"

#include <map>
#include <set>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"
#include "trainer/training/tensor_file.h"

namespace mg {
namespace nn = torch::nn;

namespace {

nn::Sequential output_net_of(int64_t in, int64_t mid, int64_t out) {
  return nn::Sequential(nn::Linear(in, mid), nn::LayerNorm(nn::LayerNormOptions({mid})),
                        nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)),
                        nn::Linear(mid, out));
}

nn::GRU bigru(int64_t in, int64_t hidden) {
  return nn::GRU(nn::GRUOptions(in, hidden).batch_first(true).bidirectional(true));
}

}  // namespace

MovementEncoderImpl::MovementEncoderImpl(int64_t input_dim, int64_t hidden, int64_t output) {
  main = register_module(
      "main", nn::Sequential(nn::Conv1d(nn::Conv1dOptions(input_dim, hidden, 4).stride(2).padding(1)),
                             nn::Dropout(0.2), nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)),
                             nn::Conv1d(nn::Conv1dOptions(hidden, output, 4).stride(2).padding(1)),
                             nn::Dropout(0.2), nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2))));
  out_net = register_module("out_net", nn::Linear(output, output));
}

torch::Tensor MovementEncoderImpl::forward(const torch::Tensor& x) {
  auto h = main->forward(x.permute({0, 2, 1}));  // (B, C, T) -> (B, 512, T/4)
  return out_net->forward(h.permute({0, 2, 1}));
}

torch::Tensor bigru_co_forward(nn::GRU& gru, const torch::Tensor& hidden, nn::Sequential& output_net,
                               const torch::Tensor& x, const torch::Tensor& lengths) {
  const int64_t b = x.size(0);
  auto packed = nn::utils::rnn::pack_padded_sequence(x, lengths.to(torch::kCPU, torch::kLong),
                                                     /*batch_first=*/true, /*enforce_sorted=*/false);
  auto h0 = hidden.repeat({1, b, 1}).contiguous();
  auto result = gru->forward_with_packed_input(packed, h0);
  auto last = std::get<1>(result);  // (2, B, H), in the original batch order
  return output_net->forward(torch::cat({last[0], last[1]}, -1));
}

TextEncoderImpl::TextEncoderImpl(int64_t word_dim, int64_t pos_dim, int64_t hid, int64_t output) {
  pos_emb = register_module("pos_emb", nn::Linear(pos_dim, word_dim));
  input_emb = register_module("input_emb", nn::Linear(word_dim, hid));
  gru = register_module("gru", bigru(hid, hid));
  output_net = register_module("output_net", output_net_of(2 * hid, hid, output));
  hidden = register_parameter("hidden", torch::randn({2, 1, hid}));
}

torch::Tensor TextEncoderImpl::forward(const torch::Tensor& words, const torch::Tensor& pos,
                                       const torch::Tensor& lengths) {
  auto x = input_emb->forward(words + pos_emb->forward(pos));
  return bigru_co_forward(gru, hidden, output_net, x, lengths);
}

MotionEncoderImpl::MotionEncoderImpl(int64_t input, int64_t hid, int64_t output) {
  input_emb = register_module("input_emb", nn::Linear(input, hid));
  gru = register_module("gru", bigru(hid, hid));
  output_net = register_module("output_net", output_net_of(2 * hid, hid, output));
  hidden = register_parameter("hidden", torch::randn({2, 1, hid}));
}

torch::Tensor MotionEncoderImpl::forward(const torch::Tensor& movements, const torch::Tensor& lengths) {
  return bigru_co_forward(gru, hidden, output_net, input_emb->forward(movements), lengths);
}

EvaluatorDims EvaluatorDims::of_file(const std::string& path) {
  auto file = SafetensorsFile::open(path);
  auto dim = [&](const std::string& name, size_t rank, size_t axis) {
    const TensorView* v = file->find(name);
    if (!v || v->shape.size() != rank)
      throw bad_input("missing or malformed tensor (it fixes the evaluator's sizes)").file(path).field(name);
    return v->shape[axis];
  };
  EvaluatorDims d;
  d.movement_hidden = dim("movement_encoder.main.0.weight", 3, 0);
  d.movement_latent = dim("movement_encoder.out_net.weight", 2, 0);
  d.motion_hidden = dim("motion_encoder.input_emb.weight", 2, 0);
  d.embedding = dim("motion_encoder.output_net.3.weight", 2, 0);
  d.word_dim = dim("text_encoder.pos_emb.weight", 2, 0);
  d.pos_dim = dim("text_encoder.pos_emb.weight", 2, 1);
  d.text_hidden = dim("text_encoder.input_emb.weight", 2, 0);
  return d;
}

T2mEvaluator::T2mEvaluator(int64_t feature_dim, EvaluatorDims dims)
    : feature_dim_(feature_dim), dims_(dims),
      movement_(feature_dim - 4, dims.movement_hidden, dims.movement_latent),
      motion_(dims.movement_latent, dims.motion_hidden, dims.embedding),
      text_(dims.word_dim, dims.pos_dim, dims.text_hidden, dims.embedding) {
  train(false);
}

T2mEvaluator T2mEvaluator::from_file(const std::string& path, int64_t feature_dim) {
  T2mEvaluator ev(feature_dim, EvaluatorDims::of_file(path));
  ev.load(path);
  return ev;
}

void T2mEvaluator::train(bool on) {
  movement_->train(on);
  motion_->train(on);
  text_->train(on);
}

void T2mEvaluator::to(const torch::Device& device) {
  movement_->to(device);
  motion_->to(device);
  text_->to(device);
}

void T2mEvaluator::save(const std::string& path, const std::map<std::string, std::string>& metadata) const {
  save_tensors(path, named_tensors(), metadata);
}

std::vector<std::pair<std::string, torch::Tensor>> T2mEvaluator::named_tensors() const {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  auto add = [&](const std::string& prefix, const nn::Module& m) {
    for (const auto& p : m.named_parameters()) out.emplace_back(prefix + p.key(), p.value());
  };
  add("movement_encoder.", *movement_);
  add("motion_encoder.", *motion_);
  add("text_encoder.", *text_);
  return out;
}

void T2mEvaluator::load(const std::string& path) {
  auto file = SafetensorsFile::open(path);
  torch::NoGradGuard no_grad;
  std::set<std::string> used;
  std::vector<std::string> missing, misshaped;
  for (auto& [name, param] : named_tensors()) {
    const TensorView* v = file->find(name);
    if (!v) { missing.push_back(name); continue; }
    used.insert(name);
    if (v->dtype != DType::F32 || v->shape != param.sizes().vec()) { misshaped.push_back(name); continue; }
    param.copy_(torch::from_blob(const_cast<uint8_t*>(v->data), v->shape, torch::kFloat32));
  }
  std::vector<std::string> unexpected;
  for (const auto& t : file->tensors())
    if (!used.count(t.name)) unexpected.push_back(t.name);
  if (missing.empty() && misshaped.empty() && unexpected.empty()) return;
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size() && i < 8; ++i) s += (i ? ", " : "") + v[i];
    return s + (v.size() > 8 ? ", ... (" + std::to_string(v.size()) + " in all)" : "");
  };
  std::string msg = "evaluator weights do not match the T2M evaluator:";
  if (!missing.empty()) msg += " missing [" + list(missing) + "]";
  if (!misshaped.empty()) msg += " wrong dtype/shape [" + list(misshaped) + "]";
  if (!unexpected.empty()) msg += " unexpected [" + list(unexpected) + "]";
  throw bad_input(msg).file(path);
}

torch::Tensor T2mEvaluator::embed_motions(const torch::Tensor& motions, const torch::Tensor& lengths) {
  torch::NoGradGuard no_grad;
  auto x = motions.narrow(2, 0, motions.size(2) - 4);  // contacts are not used
  return motion_embedding(movement_->forward(x), lengths);
}

torch::Tensor T2mEvaluator::embed_texts(const torch::Tensor& words, const torch::Tensor& pos,
                                        const torch::Tensor& lengths) {
  torch::NoGradGuard no_grad;
  return text_embedding(words, pos, lengths);
}

torch::Tensor T2mEvaluator::motion_embedding(const torch::Tensor& movements, const torch::Tensor& lengths) {
  auto m_lens = torch::div(lengths.to(torch::kLong), 4, "floor").clamp_min(1);
  return motion_->forward(movements, m_lens);
}

torch::Tensor T2mEvaluator::text_embedding(const torch::Tensor& words, const torch::Tensor& pos,
                                           const torch::Tensor& lengths) {
  return text_->forward(words, pos, lengths);
}

}  // namespace mg
