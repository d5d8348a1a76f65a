#pragma once
// Logging setup: spdlog, one logger for the process, tagged with the MPI rank when there
// is one ("[r1]"). Rank 0 logs at info by default, other ranks at warn.
#include <spdlog/spdlog.h>

#include <string>

namespace mg {

// Call once at start-up. `rank` < 0 means "not distributed" (no tag).
// `level` is one of trace, debug, info, warn, error.
void init_logging(int rank = -1, const std::string& level = "info");

}  // namespace mg
