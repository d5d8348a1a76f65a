#pragma once
// Logging: one spdlog logger for the process. Each line carries the date and time to the
// millisecond and, in a distributed run, the rank:
//   2026-12-16 19:04:34.123 I [r1] message
// Lines go to stderr and, once set_log_file() named a file, are appended to it as well
// (every stage invocation appends to <work_dir>/logs/<stage>.log). In a distributed run
// only rank 0 writes the file: the other ranks log warnings and errors only, on stderr,
// which mpirun and Slurm collect.
#include <spdlog/spdlog.h>

#include <string>

namespace mg {

// The levels a user may name (run.log_level, --log-level, SPDLOG_LEVEL).
constexpr const char* kLogLevels = "trace, debug, info, warn, error";

// Call at start-up; call again to change the rank or the level (e.g. once MPI has
// started). `rank` < 0: the rank an MPI launcher gave this process in its environment
// (OMPI_COMM_WORLD_RANK, PMIX_RANK, PMI_RANK), so that a rank is tagged, and only rank 0
// writes the log file, from its first line on; none there means "not distributed" (no
// tag). Ranks above 0 log at warn or above. `level` is one of kLogLevels (mg::Error
// otherwise).
void init_logging(int rank = -1, const std::string& level = "info");

// From now on also append to `path` (its folder is created; mg::Error, exit 2, when it
// cannot be opened); "" stops writing a file. Keeps the current rank and level.
void set_log_file(const std::string& path);
// The file set_log_file() last named ("" when none).
const std::string& log_file();

// The level to log at: `flag` (--log-level) when not empty, else the SPDLOG_LEVEL
// environment variable when set, else `configured` (run.log_level). An invalid value is
// an mg::Error (exit 2) naming where it came from.
std::string resolve_log_level(const std::string& flag, const std::string& configured);

// Reports the error that ends the process: through the logger (stderr and the log
// file, so a stage's log says why it failed) once init_logging() ran, else on stderr.
void log_fatal(const std::string& text);

}  // namespace mg
