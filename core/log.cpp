#include "core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace mg {

void init_logging(int rank, const std::string& level) {
  spdlog::drop("motiongpt");  // idempotent: a second call reconfigures
  auto logger = spdlog::stderr_color_mt("motiongpt");
  std::string tag = rank >= 0 ? "[r" + std::to_string(rank) + "] " : "";
  logger->set_pattern("%H:%M:%S %^%L%$ " + tag + "%v");
  auto lvl = spdlog::level::from_str(level);
  if (rank > 0 && lvl < spdlog::level::warn) lvl = spdlog::level::warn;
  logger->set_level(lvl);
  spdlog::set_default_logger(logger);
}

}  // namespace mg
