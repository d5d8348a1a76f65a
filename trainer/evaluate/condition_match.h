#pragma once
// Whether an answer honours its pose condition, "at its place": init — the answer starts
// with the condition codes; last — it ends with them; key — they appear in it in order
// (a subsequence); inbetween — it starts with the first and ends with the last
// init_codes / last_codes of the condition.
#include <cstdint>
#include <vector>

#include "dataprep/h5/instructions_file.h"

namespace mg {

bool reproduces_condition(TaskKind task, const std::vector<int64_t>& answer, const std::vector<int64_t>& condition,
                          int init_codes = 1, int last_codes = 1);

}  // namespace mg
