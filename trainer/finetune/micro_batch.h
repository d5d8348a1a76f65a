#pragma once
// Micro-batches and the masked next-token loss (docs/method.md#loss, with the
// reference's defects fixed: right padding, positions from 0 per row).
// Shapes: B examples, T longest (truncated) length, H hidden, V vocab, N loss tokens.
//   tokens  (B,T) int64  right-padded with 0; the model masks keys past `lengths`
//   targets (B,T) int64  targets[b,t] = tokens[b,t+1] when that token is in the loss,
//                        else -1 (prompt tokens with loss_on response, padding, and the
//                        last column, which predicts nothing)
// loss_on response: the response and EOS (token index >= prompt_len), paper Eq. 4.
// loss_on all: every token after BOS (the reference code's mask_inputs=False).
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "dataprep/h5/instructions_file.h"

namespace mg {

class LlamaModel;

enum class LossOn { Response, All };

struct MicroBatch {
  torch::Tensor tokens;      // (B,T) int64
  torch::Tensor lengths;     // (B) int64
  torch::Tensor targets;     // (B,T) int64, -1 = not in the loss
  int64_t loss_tokens = 0;   // targets != -1
  int64_t real_tokens = 0;   // sum of lengths (throughput counts these)
};

// finetune.answer_noise: each input token of an answer (EOS excluded) that is a code
// token becomes, with probability `share`, a code token drawn uniformly; the targets keep
// the true tokens. Example i's draws come from SplitMix64(seed, {i}), so a step's noise is
// a function of (seed, the step's examples) and a resumed run replays it.
struct AnswerNoise {
  double share = 0;
  std::vector<int64_t> code_tokens;  // sorted ids of the pieces made only of digits
  uint64_t seed = 0;
};
// The digit-only pieces of the tokenizer at `path` (LLaMA's "0".."9"; the demo's one
// piece per code), for AnswerNoise::code_tokens.
std::vector<int64_t> code_token_ids(const std::string& tokenizer_path);

// Builds the micro-batch of `examples` (indices into `split`), each truncated to
// max_len tokens, on `device`, with `noise` on the answers' input tokens when given.
MicroBatch make_micro_batch(const InstructionSplit& split, const std::vector<int64_t>& examples,
                            int64_t max_len, LossOn loss_on, const torch::Device& device,
                            const AnswerNoise* noise = nullptr);

// Sum (not mean) of the cross-entropy over the loss tokens, float32 scalar: the caller
// divides by the global token count after the gradient sync. The LM head runs only on
// the N rows that are in the loss, chunked (LlamaModel::token_loss).
torch::Tensor summed_token_loss(LlamaModel& model, const MicroBatch& batch);

}  // namespace mg
