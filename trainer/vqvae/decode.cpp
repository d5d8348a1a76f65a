#include "trainer/vqvae/decode.h"

#include <torch/torch.h>

#include "core/error.h"
#include "dataprep/motion/recovery.h"
#include "trainer/runtime/device.h"
#include "dataprep/motion/normalization.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg {

struct MotionDecoder::Impl {
  torch::Device device{torch::kCPU};
  Vqvae model{nullptr};
  VqvaeModelOptions opts;
  std::vector<float> mean, std;
};

MotionDecoder::MotionDecoder(const std::string& weights_path, const VqvaeModelOptions& model,
                             std::vector<float> mean, std::vector<float> std, const std::string& device)
    : impl_(std::make_unique<Impl>()) {
  impl_->device = resolve_device(device);
  impl_->model = load_vqvae(weights_path, model, impl_->device);
  impl_->model->eval();
  impl_->opts = model;
  check_stats(mean, std, impl_->model->feature_dim, "Mean/Std");
  impl_->mean = std::move(mean);
  impl_->std = std::move(std);
}

MotionDecoder::~MotionDecoder() = default;
MotionDecoder::MotionDecoder(MotionDecoder&&) noexcept = default;
MotionDecoder& MotionDecoder::operator=(MotionDecoder&&) noexcept = default;

int MotionDecoder::feature_dim() const { return impl_->model->feature_dim; }
int MotionDecoder::nb_code() const { return impl_->opts.nb_code; }

namespace {

void check_codes(const std::vector<int64_t>& codes, int64_t nb_code, const std::string& field) {
  if (codes.empty()) throw bad_input("no codes to decode").field(field);
  for (size_t i = 0; i < codes.size(); ++i)
    if (codes[i] < 0 || codes[i] >= nb_code)
      throw bad_input("code " + std::to_string(codes[i]) + " outside [0, " + std::to_string(nb_code) + ")")
          .field(field).row(int64_t(i));
}

torch::Tensor code_tensor(const std::vector<int64_t>& codes, torch::Device device) {
  return torch::from_blob(const_cast<int64_t*>(codes.data()), {1, int64_t(codes.size())}, torch::kInt64)
      .to(device);
}

}  // namespace

DecodedMotion MotionDecoder::decode(const std::vector<int64_t>& codes, const std::string& field) const {
  check_codes(codes, impl_->opts.nb_code, field);
  torch::NoGradGuard no_grad;
  auto feats = impl_->model->decode(code_tensor(codes, impl_->device)).to(torch::kCPU).contiguous();  // (1, T, F)
  DecodedMotion d;
  d.frames = feats.size(1);
  d.feature_dim = impl_->model->feature_dim;
  d.joints = (d.feature_dim + 1) / 12;
  d.features.assign(feats.data_ptr<float>(), feats.data_ptr<float>() + feats.numel());
  denormalize_rows(d.features.data(), d.frames, d.feature_dim, impl_->mean, impl_->std);
  d.positions = recover_from_ric(d.features.data(), d.frames, d.feature_dim);
  return d;
}

std::vector<double> MotionDecoder::round_trip_distance(const std::vector<int64_t>& codes) const {
  check_codes(codes, impl_->opts.nb_code, "codes");
  torch::NoGradGuard no_grad;
  Vqvae& m = impl_->model;
  const torch::Tensor c = code_tensor(codes, impl_->device);
  const torch::Tensor feats = m->decode(c);                                   // (1, T, F) normalized
  const torch::Tensor z = m->encoder->forward(feats.permute({0, 2, 1}))[0].t();  // (L, D)
  if (z.size(0) != int64_t(codes.size()))
    throw internal_error("round_trip_distance: " + std::to_string(codes.size()) + " codes encode back to " +
                         std::to_string(z.size(0)) + " latents");
  const torch::Tensor e = m->quantizer->codebook.index_select(0, c[0]);
  const torch::Tensor d = (z - e).pow(2).sum(1).to(torch::kCPU, torch::kDouble).contiguous();
  return std::vector<double>(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
}

DecodedMotion decode_motion(const std::string& weights_path, const VqvaeModelOptions& model,
                            const std::vector<int64_t>& codes, const std::vector<float>& mean,
                            const std::vector<float>& std, const std::string& device) {
  return MotionDecoder(weights_path, model, mean, std, device).decode(codes, "--codes");
}

}  // namespace mg
