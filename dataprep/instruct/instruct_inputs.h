#pragma once
// The inputs of the instruct stage, read and cross-checked once (see instruct.h for the
// checks), and the demo tokenizer's training corpus.
#include <string>
#include <vector>

#include "dataprep/h5/codes_file.h"
#include "dataprep/instruct/caption_pairing.h"
#include "dataprep/instruct/instruct.h"
#include "dataprep/instruct/motion_captions.h"

namespace mg {

struct InstructInputs {
  CodesFile codes;
  MotionCaptions captions;
  CaptionPairing pairing;
  std::string codes_sha256, motions_sha256;
};

// Reads codes.h5 and the captions of motions.h5, checks the hash link and the listed
// splits, pairs captions with code sequences.
InstructInputs load_instruct_inputs(const InstructOptions& options, const InstructPaths& paths);

// Sentences for train_tokenizer: the captions of the train sequences, every task's
// prompt text, and the code strings of the train sequences, so the demo tokenizer knows
// the template words and digits as the LLaMA one does.
std::vector<std::string> tokenizer_corpus(const InstructInputs& inputs,
                                          const InstructOptions& options);

}  // namespace mg
