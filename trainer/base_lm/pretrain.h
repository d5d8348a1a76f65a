#pragma once
// Full-parameter pretraining of the demo's small base LLaMA as a plain language model on
// PretrainCorpus documents (next-token loss on every token), one process. Step s trains
// on documents [s * batch, (s + 1) * batch): the run is a pure function of the seed.
#include <cstdint>
#include <string>

#include "trainer/base_lm/base_lm_options.h"
#include "trainer/base_lm/pretrain_corpus.h"

namespace mg {

class LlamaModel;

struct PretrainReport {
  int64_t steps = 0;
  double first_loss = 0, last_loss = 0;  // mean token loss of the first and last steps
  double seconds = 0;
};

// Teacher-forced share of the code tokens of the second half of `documents` held-out
// copy documents (PretrainCorpus::held_out_copy) that `model` predicts exactly (argmax):
// near 1 when the base copies from its context, near 1 / codebook when it cannot.
double copy_accuracy(LlamaModel& model, const PretrainCorpus& corpus, const Tokenizer& tokenizer,
                     int documents);

// Trains every base parameter of `model` (float32, owned tensors) in place.
PretrainReport pretrain_base(LlamaModel& model, const PretrainCorpus& corpus, const Tokenizer& tokenizer,
                             const BaseLmOptions& opts);

}  // namespace mg
