// Activation checkpointing of a decoder layer (LlamaModel::set_activation_checkpointing).
//
// The forward runs the layer without recording (the Function's forward), keeping its
// input and the random state it started from. The backward restores that state, runs
// the layer again with recording on, back-propagates the incoming gradient through it
// (the LoRA, or base, parameters accumulate their gradients as without checkpointing)
// and hands the input's gradient on; then the random state is set back to where the
// backward found it, so the stream of draws is the one of a run without checkpointing.
// Peak memory: one layer's activations instead of all of them.
#include <mutex>

#include "trainer/llama/llama_model.h"

namespace mg {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

namespace {

at::Generator default_generator(const torch::Device& d) { return at::globalContext().defaultGenerator(d); }

torch::Tensor generator_state(at::Generator& g) {
  std::lock_guard<std::mutex> lock(g.mutex());
  return g.get_state();
}

void set_generator_state(at::Generator& g, const torch::Tensor& state) {
  std::lock_guard<std::mutex> lock(g.mutex());
  g.set_state(state);
}

}  // namespace

struct CheckpointedBlock : torch::autograd::Function<CheckpointedBlock> {
  static torch::Tensor forward(AutogradContext* ctx, LlamaModel* model, int64_t layer, const torch::Tensor& x,
                               const torch::Tensor& cos, const torch::Tensor& sin, const torch::Tensor& mask) {
    at::Generator gen = default_generator(x.device());
    // The model outlives the graph of its own forward; the Function can only carry
    // IValues, so the pointer travels as an integer.
    ctx->saved_data["model"] = int64_t(reinterpret_cast<intptr_t>(model));
    ctx->saved_data["layer"] = layer;
    ctx->saved_data["rng"] = generator_state(gen);
    ctx->save_for_backward({x, cos, sin, mask});
    return model->block(layer, x, cos, sin, mask, nullptr, {});
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_out) {
    auto* model = reinterpret_cast<LlamaModel*>(intptr_t(ctx->saved_data["model"].toInt()));
    const int64_t layer = ctx->saved_data["layer"].toInt();
    const variable_list saved = ctx->get_saved_variables();
    torch::Tensor x = saved[0].detach().requires_grad_(true);
    at::Generator gen = default_generator(x.device());
    const torch::Tensor resume = generator_state(gen);
    set_generator_state(gen, ctx->saved_data["rng"].toTensor());
    torch::Tensor y;
    {
      torch::AutoGradMode record(true);
      y = model->block(layer, x, saved[1], saved[2], saved[3], nullptr, {});
    }
    set_generator_state(gen, resume);
    torch::autograd::backward({y}, {grad_out[0]});
    return {torch::Tensor(), torch::Tensor(), x.grad(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

torch::Tensor LlamaModel::checkpointed_block(int64_t l, const torch::Tensor& x, const torch::Tensor& cos,
                                             const torch::Tensor& sin, const torch::Tensor& mask) {
  return CheckpointedBlock::apply(this, l, x, cos, sin, mask);
}

}  // namespace mg
