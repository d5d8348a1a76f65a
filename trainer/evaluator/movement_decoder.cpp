#include "trainer/evaluator/movement_decoder.h"

namespace mg {
namespace nn = torch::nn;

MovementDecoderImpl::MovementDecoderImpl(int64_t latent, int64_t hidden, int64_t output) {
  auto up = [](int64_t in, int64_t out) {
    return nn::ConvTranspose1d(nn::ConvTranspose1dOptions(in, out, 4).stride(2).padding(1));
  };
  main = register_module("main", nn::Sequential(up(latent, hidden), nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)),
                                                up(hidden, output), nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2))));
  out_net = register_module("out_net", nn::Linear(output, output));
}

torch::Tensor MovementDecoderImpl::forward(const torch::Tensor& latent) {
  return out_net->forward(main->forward(latent.permute({0, 2, 1})).permute({0, 2, 1}));
}

}  // namespace mg
