#pragma once
// Small motions.h5 / codes.h5 pairs for the instruct tests, written through the real
// writers (write_motions / write_codes). Clip lengths, codes, crop offsets and caption
// spans come from a fixed LCG, so every test sees the same data.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/instructions_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/instruct/answer_layout.h"
#include "dataprep/instruct/instruct.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg::test {

struct InstructData {
  MotionsFile motions;
  CodesFile codes;
};

// `clips` clips (about 70% train, 15% val, 15% test), 10..49 codes each, 1..3 captions per
// clip of which about a third have a time span; crop offsets 0..3 rows.
InstructData make_instruct_data(int clips, uint32_t seed = 1);

// Writes both files into `dir` (motions.h5, codes.h5; the codes' motions_sha256 set to
// the written motions file) and returns the paths with tokenizer = the LLaMA fixture and
// output = dir/instructions.h5.
InstructPaths write_instruct_data(const InstructData& data, const std::string& dir);

// Decodes every example of `file` with `tokenizer` and checks BOS/EOS framing, that the
// prompt ends in "### Response:", the caption, the condition of each task, and that the
// parsed answer equals the source codes of its caption's span (docs/method.md#caption-pairing,
// computed here), last to first for the tasks in `reversed`; with a key-list
// `key_layout`, a key answer must list the condition's codes and then the runs around
// them (keys_first) or the motion with a ';' before each key (keys_then_motion,
// docs/method.md#answer-layouts), which are joined here to give the source codes.
void check_round_trip(const InstructData& data, const InstructionsFile& file,
                      const Tokenizer& tokenizer, const std::vector<TaskKind>& reversed = {},
                      AnswerLayout key_layout = AnswerLayout::Time);

// The reference options plus honoured spans that the small data can exercise.
InstructOptions test_options();

}  // namespace mg::test
