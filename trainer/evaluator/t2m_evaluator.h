#pragma once
// The text-to-motion evaluator networks (Guo et al. 2022) used by every HumanML3D /
// KIT-ML paper for FID, R-Precision, MM-Dist and Diversity (docs/method.md#the-evaluator).
// Parameter names mirror the released `finest.tar` state dicts, prefixed
// `text_encoder.`, `motion_encoder.`, `movement_encoder.`, so a converted safetensors
// file loads with no renaming. The sizes are those of the released model by default;
// an evaluator trained by `evaluator-train` may be smaller, and a file's sizes are read
// from its tensor shapes (docs/formats.md#evaluator-weights).
#include <torch/torch.h>

#include <map>
#include <string>

namespace mg {

struct EvaluatorDims {
  int64_t word_dim = 300;         // word vectors (GloVe, or learned by evaluator-train)
  int64_t pos_dim = 15;           // POS one-hots (evaluator_pos_classes)
  int64_t text_hidden = 512;      // text GRU (each direction)
  int64_t movement_hidden = 512;  // first movement convolution
  int64_t movement_latent = 512;  // movement codes, one per 4 frames
  int64_t motion_hidden = 1024;   // motion GRU (each direction)
  int64_t embedding = 512;        // the shared text-motion space

  // The sizes of a weight file, read from its shapes; mg::Error (BadInput) naming the
  // file when a tensor that fixes one is missing or malformed.
  static EvaluatorDims of_file(const std::string& path);
};

// MovementConvEncoder: (B, T, D-4) -> (B, T/4, latent).
struct MovementEncoderImpl : torch::nn::Module {
  MovementEncoderImpl(int64_t input_dim, int64_t hidden, int64_t output);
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

// TextEncoderBiGRUCo: word vectors (B, L, word_dim) + POS one-hots (B, L, 15) -> (B, embedding).
struct TextEncoderImpl : torch::nn::Module {
  TextEncoderImpl(int64_t word_dim, int64_t pos_dim, int64_t hidden, int64_t output);
  torch::Tensor forward(const torch::Tensor& words, const torch::Tensor& pos, const torch::Tensor& lengths);
  torch::nn::Linear pos_emb{nullptr}, input_emb{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Sequential output_net{nullptr};
  torch::Tensor hidden;  // (2, 1, text_hidden)
};
TORCH_MODULE(TextEncoder);

// MotionEncoderBiGRUCo: movement codes (B, T/4, latent) -> (B, embedding).
struct MotionEncoderImpl : torch::nn::Module {
  MotionEncoderImpl(int64_t input, int64_t hidden, int64_t output);
  torch::Tensor forward(const torch::Tensor& movements, const torch::Tensor& lengths);
  torch::nn::Linear input_emb{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Sequential output_net{nullptr};
  torch::Tensor hidden;  // (2, 1, motion_hidden)
};
TORCH_MODULE(MotionEncoder);

// The three networks together (eval mode unless train(true)).
class T2mEvaluator {
 public:
  explicit T2mEvaluator(int64_t feature_dim, EvaluatorDims dims = {});
  // A model with the sizes of `path`, loaded strictly (load()).
  static T2mEvaluator from_file(const std::string& path, int64_t feature_dim);

  // Loads every tensor of `path` (safetensors, names as above) and checks that each
  // parameter is present with the right shape; mg::Error (BadInput) lists what is
  // missing, unexpected or mis-shaped.
  void load(const std::string& path);
  // Writes every tensor by its released name, atomically.
  void save(const std::string& path, const std::map<std::string, std::string>& metadata) const;

  // motions (B, T, D) normalized with the evaluator statistics, lengths (B) in frames.
  torch::Tensor embed_motions(const torch::Tensor& motions, const torch::Tensor& lengths);
  torch::Tensor embed_texts(const torch::Tensor& words, const torch::Tensor& pos,
                            const torch::Tensor& lengths);
  // The same with autograd (training): movements from the movement encoder.
  torch::Tensor motion_embedding(const torch::Tensor& movements, const torch::Tensor& lengths);
  torch::Tensor text_embedding(const torch::Tensor& words, const torch::Tensor& pos, const torch::Tensor& lengths);
  // Every parameter by its released name.
  std::vector<std::pair<std::string, torch::Tensor>> named_tensors() const;

  void train(bool on);
  void to(const torch::Device& device);
  int64_t feature_dim() const { return feature_dim_; }
  const EvaluatorDims& dims() const { return dims_; }
  MovementEncoder& movement() { return movement_; }

 private:
  int64_t feature_dim_;
  EvaluatorDims dims_;
  MovementEncoder movement_{nullptr};
  MotionEncoder motion_{nullptr};
  TextEncoder text_{nullptr};
};

}  // namespace mg
