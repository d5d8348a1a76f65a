#pragma once
// The `instruct` stage as a library call: codes.h5 + motions.h5 captions + tokenizer.model
// -> instructions.h5 and <stem>.stats.json (layout in dataprep/h5/instructions_file.h).
//
// Checks before any work, each an mg::Error (exit 2) naming the file and field:
//   codes.h5 @motions_sha256 must equal the sha256 of motions.h5; motions.h5 must have
//   captions; the tokenizer must be a SentencePiece model; every listed split must have
//   sequences in codes.h5 and must come out with at least one example.
// Outputs are written atomically and only after everything was built, so a failure
// leaves no file (and an older complete output untouched).
#include <cstdint>
#include <string>

#include "dataprep/instruct/instruct_options.h"
#include "dataprep/instruct/instruct_stats.h"

namespace mg {

struct InstructPaths {
  std::string codes, motions, tokenizer, output;   // resolved (work_dir applied)
};

struct InstructReport {
  InstructStats stats;
  std::string stats_path;
  int64_t examples = 0;
  double examples_per_s = 0;   // building + tokenizing throughput
};

// `seed` is the resolved seed (instruct.seed, or run.seed when that is -1); `threads`
// >= 1 workers; `config_yaml` is stored in the file's `config` attribute.
InstructReport run_instruct(const InstructOptions& options, const InstructPaths& paths,
                            uint64_t seed, int threads, const std::string& config_yaml);

// `instruct --show N`: the first `count` examples of the first listed split, rendered as
// text with their token counts. Reads the same inputs with the same checks; writes
// nothing (a demo tokenizer is trained into a temporary folder).
std::string preview_instruct(const InstructOptions& options, const InstructPaths& paths,
                             uint64_t seed, int64_t count);

}  // namespace mg
