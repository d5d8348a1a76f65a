#pragma once
// The movement autoencoder's decoder (text-to-motion's MovementConvDecoder): it trains
// the movement encoder in evaluator-train's first phase and is not part of the exported
// evaluator. (B, T/4, latent) -> (B, T, output).
#include <torch/torch.h>

namespace mg {

struct MovementDecoderImpl : torch::nn::Module {
  MovementDecoderImpl(int64_t latent, int64_t hidden, int64_t output);
  torch::Tensor forward(const torch::Tensor& latent);
  torch::nn::Sequential main{nullptr};
  torch::nn::Linear out_net{nullptr};
};
TORCH_MODULE(MovementDecoder);

}  // namespace mg
