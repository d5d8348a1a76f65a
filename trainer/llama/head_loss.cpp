// LlamaModel::token_loss: the summed next-token cross-entropy through the frozen LM head,
// chunked over rows, with d loss / d hidden computed in the same pass.
//
// Why: the head is frozen, so the whole backward of "head + cross-entropy" is
// dh = (softmax(h W^T) - onehot(target)) W. Computing it while the chunk's logits are
// hot means the (N, V) logits (128 MB for 1k tokens x 32k vocab) never exist, and
// log-softmax runs once instead of forward + backward passes over them.
#include "core/error.h"
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// Default rows per chunk: 8 Mi logits, ~32 MB of float32 (256 rows of a 32k vocabulary):
// fewer rows make the two head GEMMs inefficient (bench/README.md has the measurement).
int64_t default_chunk_rows(int64_t vocab) { return std::max<int64_t>(16, (int64_t(8) << 20) / vocab); }

struct HeadLoss : torch::autograd::Function<HeadLoss> {
  // hidden (N,H) compute dtype; head (V,H) any float dtype; targets (N) int64.
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& hidden, const torch::Tensor& head,
                               const torch::Tensor& targets, int64_t step) {
    const bool want_grad = hidden.requires_grad();
    const auto wide = hidden.scalar_type() == torch::kFloat64 ? torch::kFloat64 : torch::kFloat32;
    const torch::Tensor w = head.scalar_type() == hidden.scalar_type() ? head : head.to(hidden.scalar_type());
    const int64_t N = hidden.size(0);
    torch::Tensor loss = torch::zeros({}, hidden.options().dtype(wide));
    torch::Tensor grad = want_grad ? torch::empty_like(hidden) : torch::Tensor();
    for (int64_t r = 0; r < N; r += step) {
      const int64_t n = std::min(step, N - r);
      const torch::Tensor t = targets.narrow(0, r, n).unsqueeze(1);                  // (n,1)
      torch::Tensor logp = torch::log_softmax(torch::mm(hidden.narrow(0, r, n), w.t()).to(wide), 1);  // (n,V)
      loss.sub_(logp.gather(1, t).sum());
      if (!want_grad) continue;
      torch::Tensor p = logp.exp_();                                                 // softmax, in place
      p.scatter_add_(1, t, torch::full({n, 1}, -1.0, p.options()));                  // - onehot
      torch::Tensor g = grad.narrow(0, r, n);
      torch::mm_out(g, p.to(hidden.scalar_type()), w);
    }
    if (want_grad) ctx->save_for_backward({grad});
    return loss;
  }
  static variable_list backward(AutogradContext* ctx, variable_list grad_out) {
    const torch::Tensor grad = ctx->get_saved_variables()[0];
    return {grad * grad_out[0].to(grad.scalar_type()), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor LlamaModel::token_loss(const torch::Tensor& hidden, const torch::Tensor& targets, int64_t chunk_rows) {
  if (hidden.dim() != 2 || hidden.size(1) != config_.hidden_size)
    throw bad_input("token_loss: hidden rows must be (N, " + std::to_string(config_.hidden_size) + ")");
  if (targets.dim() != 1 || targets.size(0) != hidden.size(0) || targets.scalar_type() != torch::kInt64)
    throw bad_input("token_loss: targets must be (N) int64 matching the hidden rows");
  if (targets.numel() > 0) {
    const auto lo = targets.min().item<int64_t>(), hi = targets.max().item<int64_t>();
    if (lo < 0 || hi >= config_.vocab_size)
      throw bad_input("token_loss: target id " + std::to_string(lo < 0 ? lo : hi) + " outside the vocabulary");
  }
  if (head_.requires_grad())  // full-parameter training: the head learns too
    return torch::nn::functional::cross_entropy(
        lm_head(hidden), targets.to(hidden.device()),
        torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum));
  const int64_t step = chunk_rows > 0 ? chunk_rows : default_chunk_rows(config_.vocab_size);
  return HeadLoss::apply(hidden, head_, targets.to(hidden.device()), step);
}

}  // namespace mg
