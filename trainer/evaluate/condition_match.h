#pragma once
// Whether an answer honours its pose condition, "at its place": init — the answer starts
// with the condition codes; last — it ends with them; key — they appear in it in order
// (a subsequence); inbetween — it starts with the condition's first split.init_codes
// and ends with its last split.last_codes.
#include <cstdint>
#include <vector>

#include "dataprep/h5/instructions_file.h"
#include "dataprep/instruct/conditions.h"

namespace mg {

bool reproduces_condition(TaskKind task, const std::vector<int64_t>& answer, const std::vector<int64_t>& condition,
                          const ConditionSplit& split);

}  // namespace mg
