#pragma once
// Full-parameter pretraining of the demo's small base LLaMA as a plain language model on
// PretrainCorpus documents (next-token loss on every token), data-parallel over the ranks
// of `comm`. Step s trains on documents [s * batch, (s + 1) * batch): the run is a pure
// function of the seed and the number of ranks (W ranks sum the micro-batches' gradients
// in another order than one: the same model to float rounding).
#include <cstdint>
#include <string>

#include "trainer/base_lm/base_lm_options.h"
#include "trainer/base_lm/pretrain_corpus.h"

namespace mg {

class Communicator;
class LlamaModel;

struct PretrainReport {
  int64_t steps = 0;
  double first_loss = 0, last_loss = 0;  // mean token loss of the first and last steps
  double seconds = 0;
  int64_t micro_batches = 0;             // computed by this rank, over all steps
};

// Teacher-forced share of the code tokens of the second half of `documents` held-out
// copy documents (PretrainCorpus::held_out_copy) that `model` predicts exactly (argmax):
// near 1 when the base copies from its context, near 1 / codebook when it cannot.
double copy_accuracy(LlamaModel& model, const PretrainCorpus& corpus, const Tokenizer& tokenizer,
                     int documents);

// Trains every base parameter of `model` (float32, owned tensors) in place; every rank
// holds the same model afterwards. The ranks share each step's micro-batches (dealt in
// snake order); one allreduce of the gradients per step; progress is logged by rank 0.
PretrainReport pretrain_base(LlamaModel& model, const PretrainCorpus& corpus, const Tokenizer& tokenizer,
                             const BaseLmOptions& opts, Communicator& comm);

}  // namespace mg
