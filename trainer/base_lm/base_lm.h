#pragma once
// Creating the demo's base model (see base_lm_options.h).
#include <string>

#include "trainer/base_lm/base_lm_options.h"

namespace mg {

class Communicator;

struct BaseLmReport {
  int64_t vocab_size = 0;
  int64_t parameters = 0;
  double pretrain_loss = 0;  // mean token loss of the last pretraining step (0 = none)
  double copy_accuracy = 0;  // copy_accuracy() of the pretrained base (0 = none)
};

struct BaseLmInputs {
  std::string tokenizer;        // the SentencePiece model the base is built around
  std::string motions, codes;   // pretraining text (with opts.pretrain_steps)
  bool runs = false;            // the key answers separate runs by ';' (a key-list layout): pretrain on it too
};

// Writes config.json + model.safetensors (float32; random, or pretrained per
// opts.pretrain_steps) + tokenizer.model (a byte copy of the tokenizer, so instructions
// made with it match the model's tokenizer hash) into `dir`. mg::Error (BadInput) if the
// tokenizer is missing or not SentencePiece, the sizes are inconsistent (hidden not
// divisible by heads, heads by kv_heads) or the pretraining inputs are bad.
// Called by every rank of `comm` (pretrain_base shares the steps among them); rank 0
// writes the folder and fills copy_accuracy. With several ranks, an error on any one of
// them ends the job (end_job_on_error), as finetune's does.
BaseLmReport create_base_lm(const std::string& dir, const BaseLmInputs& inputs, const BaseLmOptions& opts,
                            uint64_t seed, Communicator& comm);

}  // namespace mg
