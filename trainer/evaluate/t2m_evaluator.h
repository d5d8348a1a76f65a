#pragma once
// The text-to-motion evaluator networks (Guo et al. 2022) used by every HumanML3D /
// KIT-ML paper for FID, R-Precision, MM-Dist and Diversity (MOTIONGPT_REFERENCE.md
// section 7.2). Parameter names mirror the released `finest.tar` state dicts, prefixed
// `text_encoder.`, `motion_encoder.`, `movement_encoder.`, so a converted safetensors
// file loads with no renaming.
#include <torch/torch.h>

#include <string>

namespace mg {

// MovementConvEncoder: (B, T, D-4) -> (B, T/4, 512).
struct MovementEncoderImpl : torch::nn::Module {
  MovementEncoderImpl(int64_t input_dim, int64_t hidden = 512, int64_t output = 512);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Sequential main{nullptr};
  torch::nn::Linear out_net{nullptr};
};
TORCH_MODULE(MovementEncoder);

// The shared tail of both encoders: a bidirectional GRU over the valid steps (packed)
// with a learned initial state `hidden` (2, 1, H), then output_net =
// Linear(2H -> mid) -> LayerNorm -> LeakyReLU(0.2) -> Linear(mid -> out) on [h_fwd, h_bwd].
torch::Tensor bigru_co_forward(torch::nn::GRU& gru, const torch::Tensor& hidden,
                               torch::nn::Sequential& output_net, const torch::Tensor& x,
                               const torch::Tensor& lengths);

// TextEncoderBiGRUCo: word vectors (B, L, 300) + POS one-hots (B, L, 15) -> (B, 512).
struct TextEncoderImpl : torch::nn::Module {
  TextEncoderImpl(int64_t word_dim = 300, int64_t pos_dim = 15, int64_t hidden = 512, int64_t output = 512);
  torch::Tensor forward(const torch::Tensor& words, const torch::Tensor& pos, const torch::Tensor& lengths);
  torch::nn::Linear pos_emb{nullptr}, input_emb{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Sequential output_net{nullptr};
  torch::Tensor hidden;  // (2, 1, 512)
};
TORCH_MODULE(TextEncoder);

// MotionEncoderBiGRUCo: movement codes (B, T/4, 512) -> (B, 512).
struct MotionEncoderImpl : torch::nn::Module {
  MotionEncoderImpl(int64_t input = 512, int64_t hidden = 1024, int64_t output = 512);
  torch::Tensor forward(const torch::Tensor& movements, const torch::Tensor& lengths);
  torch::nn::Linear input_emb{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Sequential output_net{nullptr};
  torch::Tensor hidden;  // (2, 1, 1024)
};
TORCH_MODULE(MotionEncoder);

// The three networks together, in eval mode.
class T2mEvaluator {
 public:
  explicit T2mEvaluator(int64_t feature_dim);
  // Loads every tensor of `path` (safetensors, names as above) and checks that each
  // parameter is present with the right shape; mg::Error (BadInput) lists what is
  // missing, unexpected or mis-shaped.
  void load(const std::string& path);
  // motions (B, T, D) normalized with the evaluator statistics, lengths (B) in frames.
  torch::Tensor embed_motions(const torch::Tensor& motions, const torch::Tensor& lengths);
  torch::Tensor embed_texts(const torch::Tensor& words, const torch::Tensor& pos,
                            const torch::Tensor& lengths);
  // Every parameter by its released name.
  std::vector<std::pair<std::string, torch::Tensor>> named_tensors();

 private:
  MovementEncoder movement_{nullptr};
  MotionEncoder motion_{nullptr};
  TextEncoder text_{nullptr};
};

}  // namespace mg
