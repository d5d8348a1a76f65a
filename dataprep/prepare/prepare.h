#pragma once
// The `prepare` stage: a dataset source (HumanML3D / KIT-ML layout, BVH files, or the
// synthetic generator) -> motions.h5 (features, ids, captions, splits, Mean/Std).
#include <string>
#include <vector>

#include "dataprep/prepare/prepare_options.h"

namespace mg {

struct PrepareReport {
  int64_t clips = 0;          // clips written
  int64_t frames = 0;         // feature rows written
  int64_t skipped = 0;        // clips skipped with a counted warning
  std::vector<std::string> warnings;  // one line per skip reason (counted)
};

// Reads the source described by `opts`, writes `output_path` atomically (never a file
// that looks complete on failure). Throws mg::Error (exit 2) on fatal bad input.
PrepareReport run_prepare(const PrepareOptions& opts, const std::string& output_path);

// The files `prepare` reads for `opts` (for the stage runner's stamp); folders are
// listed as folders and hashed by their listing.
std::vector<std::string> prepare_inputs(const PrepareOptions& opts);

}  // namespace mg
