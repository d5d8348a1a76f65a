#include "core/log.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <utility>

#include "core/error.h"

namespace mg {
namespace {

// The rank an MPI launcher put in the environment (mpirun, srun, hydra); -1 if none.
int launcher_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    const char* text = std::getenv(v);
    if (!text || !*text) continue;
    char* end = nullptr;
    const long r = std::strtol(text, &end, 10);
    if (*end == '\0' && r >= 0) return int(r);
  }
  return -1;
}

struct LogState {
  bool initialized = false;
  int rank = launcher_rank();
  spdlog::level::level_enum level = spdlog::level::info;
  std::string file;
  spdlog::sink_ptr file_sink;  // `file`, opened when this process first writes it
};

LogState& state() {
  static LogState s;
  return s;
}

bool parse_level(const std::string& name, spdlog::level::level_enum& out) {
  static const std::pair<const char*, spdlog::level::level_enum> levels[] = {
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug}, {"info", spdlog::level::info},
      {"warn", spdlog::level::warn},   {"error", spdlog::level::err}};
  for (const auto& [n, l] : levels)
    if (name == n) {
      out = l;
      return true;
    }
  return false;
}

spdlog::level::level_enum level_of(const std::string& name, const std::string& where) {
  spdlog::level::level_enum l;
  if (!parse_level(name, l))
    throw bad_input("invalid log level '" + name + "'").field(where).hint(std::string("one of ") + kLogLevels);
  return l;
}

// The file sink of `path`, created on first use (its folder too).
spdlog::sink_ptr open_file_sink(const std::string& path) {
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  try {
    return std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, /*truncate=*/false);
  } catch (const spdlog::spdlog_ex& e) {
    throw bad_input(std::string("cannot open the log file: ") + e.what()).file(path);
  }
}

// Builds the process logger from the state; the previous one is replaced.
void rebuild() {
  LogState& s = state();
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!s.file.empty() && s.rank <= 0) {
    if (!s.file_sink) s.file_sink = open_file_sink(s.file);
    sinks.push_back(s.file_sink);
  }
  auto logger = std::make_shared<spdlog::logger>("motiongpt", sinks.begin(), sinks.end());
  const std::string tag = s.rank >= 0 ? "[r" + std::to_string(s.rank) + "] " : "";
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%L%$ " + tag + "%v");
  auto lvl = s.level;
  if (s.rank > 0 && lvl < spdlog::level::warn) lvl = spdlog::level::warn;
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::trace);  // a crash or kill loses no line of the file
  spdlog::drop("motiongpt");
  spdlog::set_default_logger(logger);
  s.initialized = true;
}

}  // namespace

void init_logging(int rank, const std::string& level) {
  state().rank = rank >= 0 ? rank : launcher_rank();
  state().level = level_of(level, "run.log_level");
  rebuild();
}

void set_log_file(const std::string& path) {
  LogState& s = state();
  s.file_sink.reset();
  s.file = path;
  try {
    rebuild();
  } catch (const Error&) {
    s.file.clear();
    rebuild();
    throw;
  }
}

const std::string& log_file() { return state().file; }

std::string resolve_log_level(const std::string& flag, const std::string& configured) {
  std::string level = configured, where = "run.log_level";
  const char* env = std::getenv("SPDLOG_LEVEL");
  if (!flag.empty()) level = flag, where = "--log-level";
  else if (env && *env) level = env, where = "SPDLOG_LEVEL";
  level_of(level, where);
  return level;
}

void log_fatal(const std::string& text) {
  if (state().initialized) spdlog::error("{}", text);
  else std::fprintf(stderr, "%s\n", text.c_str());
}

}  // namespace mg
