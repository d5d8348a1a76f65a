#pragma once
// Mean/Std of motions.h5 (docs/motion-representation.md#statistics): the dataset convention (column
// mean, population std averaged within the 7 groups, over every kept clip incl. mirrors)
// and the evaluator "meta" convention (root and contact groups / 25) are both stored;
// /mean and /std are the one data.stats chooses, or the .npy files data.mean_file /
// data.std_file when set (then the file's attr stats is "file").
#include <string>

#include "dataprep/h5/motions_file.h"
#include "dataprep/prepare/prepare_options.h"

namespace mg {

// Fills mean/std and the four convention vectors of `m` from its packed features.
// Throws mg::Error (BadInput) when the statistics cannot be computed (no rows, a feature
// group with zero spread) and no files were given, or a given file has the wrong shape
// or a non-positive std.
void fill_statistics(const PrepareOptions& opts, MotionsFile& m);

}  // namespace mg
