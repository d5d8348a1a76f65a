#pragma once
// The motion VQ-VAE of T2M-GPT / MotionGPT (docs/method.md#vq-vae).
//
// Shape legend: N batch, T frames (a multiple of d = downsample()), L = T/d codes,
// F feature dim (263 HumanML3D, 251 KIT), W width, D code_dim, K nb_code.
// Convolutions work channels-first (N, C, T) as the reference; the public API takes and
// returns time-major (N, T, F) tensors. Sub-module names reproduce the reference state
// dict (docs/formats.md#vq-vae-weights) so named_parameters() / named_buffers() are the checkpoint names
// without the "vqvae." prefix.
#include <torch/torch.h>

#include <cstdint>
#include <string>

#include "trainer/vqvae/vqvae_options.h"

namespace mg {

// A torch::nn::Conv1d (same `weight` / `bias` parameters and names) whose forward, in
// training with grad mode on, runs kernel-3 / stride-1 / padding = dilation
// convolutions through winograd_conv1d (2x fewer multiplications, see
// winograd_conv1d.h). Every other case — eval, no-grad (tokenize, decode, validation),
// other shapes, or `winograd` off — is torch::conv1d, unchanged.
struct VqConv1dImpl : torch::nn::Conv1dImpl {
  VqConv1dImpl(int in, int out, int k, int stride = 1, int pad = 0, int dilation = 1);
  torch::Tensor forward(const torch::Tensor& x);
  // forward(nearest x2 upsample of x); the Winograd path fuses the upsample.
  torch::Tensor forward_upsampled(const torch::Tensor& x);
  bool uses_winograd() const;  // the next forward takes the Winograd path
  int kernel, stride, pad, dilation;
  bool winograd = true;
};
TORCH_MODULE(VqConv1d);

// y = x + conv2(relu(conv1(relu(x)))); conv1 k3 with dilation d and padding d, conv2 k1.
struct ResConv1DBlockImpl : torch::nn::Module {
  ResConv1DBlockImpl(int width, int dilation);
  torch::Tensor forward(const torch::Tensor& x);  // (N, W, T) -> (N, W, T)
  VqConv1d conv1{nullptr};  // weight (W, W, 3), bias (W)
  VqConv1d conv2{nullptr};  // weight (W, W, 1), bias (W)
};
TORCH_MODULE(ResConv1DBlock);

// `depth` blocks with dilations growth^i, reversed when `reverse` (index 0 = largest).
struct Resnet1DImpl : torch::nn::Module {
  Resnet1DImpl(int width, int depth, int growth, bool reverse);
  torch::Tensor forward(const torch::Tensor& x) { return model->forward(x); }
  torch::nn::Sequential model{nullptr};  // ResConv1DBlock x depth
};
TORCH_MODULE(Resnet1D);

// A Sequential with a concrete forward, so it can nest in another Sequential (the
// reference's down / up blocks are nn.Sequential inside nn.Sequential; names "0", "1", ...).
struct ConvStackImpl : torch::nn::SequentialImpl {
  using SequentialImpl::SequentialImpl;
  torch::Tensor forward(torch::Tensor x) { return SequentialImpl::forward(x); }
};
TORCH_MODULE(ConvStack);

// The decoder's up block [0 Resnet1D, 1 Upsample x2 nearest, 2 VqConv1d k3]; when the
// conv takes the Winograd path the upsample is fused into it.
struct UpStackImpl : torch::nn::SequentialImpl {
  using SequentialImpl::SequentialImpl;
  torch::Tensor forward(torch::Tensor x);
};
TORCH_MODULE(UpStack);

struct VqEncoderImpl : torch::nn::Module {
  VqEncoderImpl(int feature_dim, const VqvaeModelOptions& o);
  torch::Tensor forward(const torch::Tensor& x) { return model->forward(x); }  // (N,F,T) -> (N,D,L)
  torch::nn::Sequential model{nullptr};
};
TORCH_MODULE(VqEncoder);

struct VqDecoderImpl : torch::nn::Module {
  VqDecoderImpl(int feature_dim, const VqvaeModelOptions& o);
  torch::Tensor forward(const torch::Tensor& z) { return model->forward(z); }  // (N,D,L) -> (N,F,T)
  torch::nn::Sequential model{nullptr};
};
TORCH_MODULE(VqDecoder);

// QuantizeEMAReset (docs/method.md#quantizer). The codebook is a buffer (in the state dict); the EMA
// statistics and the init flag are members that the trainer checkpoints too (the
// reference forgets them, so its resume re-initialises the codebook — fixed here).
struct QuantizerImpl : torch::nn::Module {
  QuantizerImpl(int nb_code, int code_dim, double mu);

  // Nearest code of each row: ||x||^2 - 2 x.b + ||b||^2, lowest index on ties. x (M, D) -> (M) int64.
  torch::Tensor nearest(const torch::Tensor& x) const;
  // First-batch initialisation: tile x (M, D) ceil(K/M) times when M < K and add
  // Gaussian noise sigma 0.01/sqrt(D) from `noise_seed`; the first K rows.
  torch::Tensor tiled_rows(const torch::Tensor& x, bool add_noise, uint64_t noise_seed) const;
  void init_codebook(const torch::Tensor& x, uint64_t noise_seed);
  // One EMA step with batch x (M, D) and its codes (M): counts, sums, decay, dead-code
  // reset from the (tiled, noised when M < K) batch rows.
  void ema_update(const torch::Tensor& x, const torch::Tensor& codes, uint64_t noise_seed);
  // Batch perplexity exp(-sum p log(p + 1e-7)) of codes (M) (logging only).
  double perplexity(const torch::Tensor& codes) const;

  int nb_code, code_dim;
  double mu;
  torch::Tensor codebook;    // (K, D) buffer
  torch::Tensor code_sum;    // (K, D) EMA of per-code sums (buffer, not a reference name)
  torch::Tensor code_count;  // (K) EMA of per-code counts (buffer, not a reference name)
  bool initialized = false;
};
TORCH_MODULE(Quantizer);

struct VqForward {
  torch::Tensor recon;       // (N, T, F) reconstructed normalized features
  torch::Tensor commit;      // () commitment loss
  torch::Tensor codes;       // (N, L) int64
  double perplexity = 0;
};

struct VqvaeImpl : torch::nn::Module {
  VqvaeImpl(int feature_dim, const VqvaeModelOptions& o);

  // Training forward (train mode): quantize with the current codebook, then update the
  // EMA statistics (init on the very first call, noise seeded by `noise_seed`);
  // straight-through estimator. Eval mode: no EMA update. x (N, T, F).
  VqForward forward(const torch::Tensor& x, uint64_t noise_seed = 0);
  torch::Tensor encode(const torch::Tensor& x);      // (N, T, F) -> (N, L) int64, no update
  torch::Tensor decode(const torch::Tensor& codes);  // (N, L) int64 -> (N, d*L, F)

  int feature_dim;
  VqvaeModelOptions opts;
  VqEncoder encoder{nullptr};
  VqDecoder decoder{nullptr};
  Quantizer quantizer{nullptr};
};
TORCH_MODULE(Vqvae);

// Winograd convolutions in training on (the default) or off (torch::conv1d everywhere).
void set_winograd(Vqvae& model, bool on);

// Reference names ("vqvae." + parameters, then the codebook) in registration order.
std::vector<std::pair<std::string, torch::Tensor>> vqvae_named_tensors(Vqvae& model);

}  // namespace mg
