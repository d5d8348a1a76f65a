#pragma once
// What the instruct stage made and dropped, per split: logged and written as JSON beside
// instructions.h5 (<stem>.stats.json), so a dataset can be judged without opening it.
#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "core/json.h"
#include "dataprep/h5/instructions_file.h"

namespace mg {

struct SplitStats {
  int64_t sequences = 0;                  // code sequences of the split in codes.h5
  int64_t sequences_without_caption = 0;  // no usable caption: no example
  std::array<int64_t, kTaskCount> examples{};          // kept, by task
  std::array<int64_t, kTaskCount> dropped_too_long{};  // over max_seq_len, by task
  int64_t boundary_merges = 0;   // prompt tokens were not a prefix (see example_tokens.h)
  int64_t answer_tokens = 0;     // of kept examples with code answers (not m2t), EOS excluded
  int64_t answer_codes = 0;      // codes in those answers

  int64_t kept() const;
  int64_t dropped() const;
  void add(const SplitStats& other);  // merges partial counts (one per worker)
};

struct InstructStats {
  std::map<std::string, SplitStats> splits;
  int64_t short_span_captions = 0;   // span captions with fewer than min_span_codes codes
  int64_t empty_captions = 0;
  double elapsed_s = 0;              // building + tokenizing (not reading or writing)
};

// JSON report; token length distributions are computed from the file's splits.
Json stats_json(const InstructStats& stats, const InstructionsFile& file);
// One info line per split and task, a warning for drops and boundary merges.
void log_stats(const InstructStats& stats, const InstructionsFile& file);
// "<dir>/<stem>.stats.json" for "<dir>/<stem>.h5".
std::string stats_path_for(const std::string& output_path);

}  // namespace mg
