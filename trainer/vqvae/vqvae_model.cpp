#include "trainer/vqvae/vqvae_model.h"

#include <ATen/CPUGeneratorImpl.h>

#include "core/random.h"
#include "trainer/vqvae/winograd_conv1d.h"

#include <algorithm>
#include <cmath>

namespace mg {
namespace nn = torch::nn;

namespace {
VqConv1d conv(int in, int out, int k, int stride = 1, int pad = 0, int dilation = 1) {
  return VqConv1d(in, out, k, stride, pad, dilation);
}
}  // namespace

VqConv1dImpl::VqConv1dImpl(int in, int out, int k, int s, int p, int d)
    : Conv1dImpl(nn::Conv1dOptions(in, out, k).stride(s).padding(p).dilation(d)),
      kernel(k), stride(s), pad(p), dilation(d) {}

bool VqConv1dImpl::uses_winograd() const {
  return winograd && kernel == 3 && stride == 1 && pad == dilation && is_training() &&
         torch::GradMode::is_enabled() && weight.device().is_cpu();
}

torch::Tensor VqConv1dImpl::forward(const torch::Tensor& x) {
  if (uses_winograd()) return winograd_conv1d(x, weight, bias, dilation);
  return Conv1dImpl::forward(x);
}

torch::Tensor VqConv1dImpl::forward_upsampled(const torch::Tensor& x) {
  if (uses_winograd()) return winograd_conv1d(x, weight, bias, dilation, /*upsample2=*/true);
  return Conv1dImpl::forward(x.repeat_interleave(2, -1));
}

torch::Tensor UpStackImpl::forward(torch::Tensor x) {
  auto* up = ptr(1)->as<nn::UpsampleImpl>();
  auto* cv = ptr(2)->as<VqConv1dImpl>();
  const auto& sf = up->options.scale_factor();
  if (cv && cv->uses_winograd() && sf && sf->size() == 1 && (*sf)[0] == 2.0) {
    x = ptr(0)->as<Resnet1DImpl>()->forward(x);
    return cv->forward_upsampled(x);
  }
  return SequentialImpl::forward(x);
}

void set_winograd(Vqvae& model, bool on) {
  for (const auto& m : model->modules())
    if (auto* c = m->as<VqConv1dImpl>()) c->winograd = on;
}

ResConv1DBlockImpl::ResConv1DBlockImpl(int width, int dilation) {
  conv1 = register_module("conv1", conv(width, width, 3, 1, dilation, dilation));
  conv2 = register_module("conv2", conv(width, width, 1));
}

torch::Tensor ResConv1DBlockImpl::forward(const torch::Tensor& x) {
  // Pre-activation; the residual adds the raw input (docs/method.md#architecture).
  return x + conv2->forward(torch::relu(conv1->forward(torch::relu(x))));
}

Resnet1DImpl::Resnet1DImpl(int width, int depth, int growth, bool reverse) {
  std::vector<int> dilations;
  for (int i = 0, d = 1; i < depth; ++i, d *= growth) dilations.push_back(d);
  // The reference builds 1, 3, 9 and reverses; the dilation is not in the checkpoint,
  // so this order is what makes imported weights mean what they meant.
  if (reverse) std::reverse(dilations.begin(), dilations.end());
  model = register_module("model", nn::Sequential());
  for (int d : dilations) model->push_back(ResConv1DBlock(width, d));
}

VqEncoderImpl::VqEncoderImpl(int feature_dim, const VqvaeModelOptions& o) {
  model = register_module("model", nn::Sequential());
  model->push_back(conv(feature_dim, o.width, 3, 1, 1));            // 0
  model->push_back(nn::ReLU());                                     // 1
  for (int i = 0; i < o.down_t; ++i) {                              // 2 .. 1+down_t
    ConvStack down;
    down->push_back(conv(o.width, o.width, 2 * o.stride_t, o.stride_t, o.stride_t / 2));
    down->push_back(Resnet1D(o.width, o.depth, o.dilation_growth, o.reverse_dilation));
    model->push_back(down);
  }
  model->push_back(conv(o.width, o.code_dim, 3, 1, 1));             // 2 + down_t
}

VqDecoderImpl::VqDecoderImpl(int feature_dim, const VqvaeModelOptions& o) {
  model = register_module("model", nn::Sequential());
  model->push_back(conv(o.code_dim, o.width, 3, 1, 1));             // 0
  model->push_back(nn::ReLU());                                     // 1
  for (int i = 0; i < o.down_t; ++i) {                              // 2 .. 1+down_t
    UpStack up;
    up->push_back(Resnet1D(o.width, o.depth, o.dilation_growth, o.reverse_dilation));
    up->push_back(nn::Upsample(nn::UpsampleOptions()
                                   .scale_factor(std::vector<double>{double(o.stride_t)})
                                   .mode(torch::kNearest)));
    up->push_back(conv(o.width, o.width, 3, 1, 1));
    model->push_back(up);
  }
  model->push_back(conv(o.width, o.width, 3, 1, 1));                // 2 + down_t
  model->push_back(nn::ReLU());
  model->push_back(conv(o.width, feature_dim, 3, 1, 1));            // 4 + down_t
}

QuantizerImpl::QuantizerImpl(int k, int d, double decay) : nb_code(k), code_dim(d), mu(decay) {
  codebook = register_buffer("codebook", torch::zeros({k, d}));
  // Buffers so that module.to(device) moves them; vqvae_named_tensors() leaves them out
  // of the reference names (they are not in the reference state dict).
  code_sum = register_buffer("code_sum", torch::zeros({k, d}));
  code_count = register_buffer("code_count", torch::zeros({k}));
}

torch::Tensor QuantizerImpl::nearest(const torch::Tensor& x) const {
  auto d = x.pow(2).sum(1, true) - 2 * torch::matmul(x, codebook.t()) +
           codebook.pow(2).sum(1).unsqueeze(0);                     // (M, K)
  return std::get<1>(d.min(1));  // CPU/CUDA min returns the first minimum
}

torch::Tensor QuantizerImpl::tiled_rows(const torch::Tensor& x, bool add_noise,
                                        uint64_t noise_seed) const {
  const int64_t m = x.size(0);
  if (m >= nb_code) return x.slice(0, 0, nb_code);
  const int64_t repeats = (nb_code + m - 1) / m;
  auto out = x.repeat({repeats, 1});
  if (add_noise) {
    // Noise comes from its own generator seeded by the caller (a pure function of the
    // run seed and the step), so a resumed run draws exactly the same values.
    auto gen = at::detail::createCPUGenerator(noise_seed);
    auto noise = torch::randn(out.sizes(), gen, torch::kFloat32).to(out.device());
    out = out + noise * (0.01 / std::sqrt(double(code_dim)));
  }
  return out.slice(0, 0, nb_code);
}

void QuantizerImpl::init_codebook(const torch::Tensor& x, uint64_t noise_seed) {
  torch::NoGradGuard no_grad;
  codebook.copy_(tiled_rows(x, true, noise_seed));
  code_sum.copy_(codebook);
  code_count.fill_(1.0);
  initialized = true;
}

void QuantizerImpl::ema_update(const torch::Tensor& x, const torch::Tensor& codes,
                               uint64_t noise_seed) {
  torch::NoGradGuard no_grad;
  auto onehot = torch::zeros({nb_code, x.size(0)}, x.options());
  onehot.scatter_(0, codes.view({1, -1}), 1.0f);
  auto sums = torch::matmul(onehot, x);                             // (K, D)
  auto counts = onehot.sum(1);                                      // (K)
  auto code_rand = tiled_rows(x, true, noise_seed);                 // (K, D) reset candidates
  code_sum.mul_(mu).add_(sums, 1.0 - mu);
  code_count.mul_(mu).add_(counts, 1.0 - mu);
  auto alive = (code_count >= 1.0).to(x.scalar_type()).unsqueeze(1);  // (K, 1)
  codebook.copy_(alive * (code_sum / code_count.unsqueeze(1)) + (1 - alive) * code_rand);
}

double QuantizerImpl::perplexity(const torch::Tensor& codes) const {
  auto counts = torch::bincount(codes.flatten().cpu(), {}, nb_code).to(torch::kFloat64);
  auto p = counts / counts.sum();
  return std::exp(-(p * torch::log(p + 1e-7)).sum().item<double>());
}

VqvaeImpl::VqvaeImpl(int dim, const VqvaeModelOptions& o) : feature_dim(dim), opts(o) {
  encoder = register_module("encoder", VqEncoder(dim, o));
  decoder = register_module("decoder", VqDecoder(dim, o));
  quantizer = register_module("quantizer", Quantizer(o.nb_code, o.code_dim, o.mu));
}

VqForward VqvaeImpl::forward(const torch::Tensor& x, uint64_t noise_seed) {
  const int64_t n = x.size(0);
  auto z = encoder->forward(x.permute({0, 2, 1}));                  // (N, D, L)
  const int64_t len = z.size(2);
  auto flat = z.permute({0, 2, 1}).reshape({-1, opts.code_dim});    // (N*L, D) sample-major
  if (is_training() && !quantizer->initialized)
    quantizer->init_codebook(flat.detach(), seed_for(noise_seed, {1}));
  VqForward out;
  auto codes = quantizer->nearest(flat.detach());                   // (N*L)
  auto xq = quantizer->codebook.index_select(0, codes);             // (N*L, D), pre-update codebook
  if (is_training()) {
    out.perplexity = quantizer->perplexity(codes);
    xq = xq.clone();  // the EMA update below rewrites the codebook in place
    quantizer->ema_update(flat.detach(), codes, seed_for(noise_seed, {2}));
  }
  out.commit = torch::mse_loss(flat, xq.detach());
  auto st = flat + (xq - flat).detach();                            // straight-through
  auto zq = st.view({n, len, opts.code_dim}).permute({0, 2, 1});    // (N, D, L)
  out.recon = decoder->forward(zq).permute({0, 2, 1});              // (N, T, F)
  out.codes = codes.view({n, len});
  return out;
}

torch::Tensor VqvaeImpl::encode(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  auto z = encoder->forward(x.permute({0, 2, 1}));                  // (N, D, L)
  auto flat = z.permute({0, 2, 1}).reshape({-1, opts.code_dim});
  return quantizer->nearest(flat).view({x.size(0), z.size(2)});
}

torch::Tensor VqvaeImpl::decode(const torch::Tensor& codes) {
  torch::NoGradGuard no_grad;
  auto zq = quantizer->codebook.index_select(0, codes.flatten())
                .view({codes.size(0), codes.size(1), opts.code_dim})
                .permute({0, 2, 1});                                // (N, D, L)
  return decoder->forward(zq).permute({0, 2, 1}).contiguous();      // (N, d*L, F)
}

std::vector<std::pair<std::string, torch::Tensor>> vqvae_named_tensors(Vqvae& model) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : model->named_parameters()) out.emplace_back("vqvae." + p.key(), p.value());
  for (const auto& b : model->named_buffers())
    if (b.key() == "quantizer.codebook") out.emplace_back("vqvae." + b.key(), b.value());
  return out;
}

}  // namespace mg
