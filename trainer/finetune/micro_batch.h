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
  int64_t loss_tokens = 0;   // targets != -1, plus the repeated rows
  int64_t real_tokens = 0;   // sum of lengths (throughput counts these)
  std::vector<int64_t> repeated;  // flat (b*T + t) loss rows counted again (key_list_weight)
};

// How fine-tuning shows the answers to the model (docs/method.md#answer-noise and
// #key-list-weight).
// Both apply to the code answers only, never to an m2t caption.
// noise (finetune.answer_noise): each input token of an answer (EOS excluded) that is a
//   code token becomes, with this probability, a code token of the same form drawn
//   uniformly (a bare code for a bare one, a comma-led one for a comma-led one, so the
//   noisy answer still reads as a code list); the targets keep the true tokens. A
//   key-list answer's key list — its tokens before `list_end` — stays clean: it is the
//   prompt's condition copied, not motion the model continues, and a corrupted key
//   teaches the model to guess the next key instead of reading it. With `clean_run_keys`
//   (keys_then_motion answers) the digits that open each later run — its key, written
//   out — stay clean too: decoding always writes them right, and the codes after a key
//   are to be learnt from the true key. Example i's draws
//   come from SplitMix64(seed, {i}), so a step's noise is a function of (seed, the step's
//   examples) and a resumed run replays it.
// key_list_weight (finetune.key_list_weight): the loss counts each target of a key list,
//   its ';' included, this many times (and the step's token count with it), so the few
//   tokens that copy the condition are not drowned by the motion's.
struct AnswerTraining {
  double noise = 0;
  int64_t key_list_weight = 1;
  std::vector<std::vector<int64_t>> forms;  // code token ids by form, each sorted
  int64_t list_end = -1;                    // the ';' piece, -1 when the tokenizer has none
  uint64_t seed = 0;
  bool clean_run_keys = false;
};
// The code pieces of the tokenizer at `path`, by form: those made only of digits (LLaMA's
// "0".."9"; the demo's "c"), then those of a comma and digits (the demo's ",c", when its
// code pieces carry their comma); and its ';' piece. mg::Error naming the field when
// noise is asked for and the tokenizer has no code piece.
AnswerTraining answer_training(const std::string& tokenizer_path, double noise, int64_t key_list_weight,
                               bool clean_run_keys = false);

// Builds the micro-batch of `examples` (indices into `split`), each truncated to
// max_len tokens, on `device`, with `answers` (noise, weights) when given.
MicroBatch make_micro_batch(const InstructionSplit& split, const std::vector<int64_t>& examples,
                            int64_t max_len, LossOn loss_on, const torch::Device& device,
                            const AnswerTraining* answers = nullptr);

// Sum (not mean) of the cross-entropy over the loss tokens, float32 scalar: the caller
// divides by the global token count after the gradient sync. The LM head runs only on
// the N rows that are in the loss, chunked (LlamaModel::token_loss).
torch::Tensor summed_token_loss(LlamaModel& model, const MicroBatch& batch);

}  // namespace mg
