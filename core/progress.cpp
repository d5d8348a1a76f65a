#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

#include "core/log.h"

namespace mg {

namespace {
std::string format_duration(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  char buf[32];
  int64_t t = int64_t(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", long(t / 3600), long(t % 3600 / 60));
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", long(t / 60), long(t % 60));
  else std::snprintf(buf, sizeof buf, "%lds", long(t));
  return buf;
}
}  // namespace

Progress::Progress(std::string label, int64_t total, std::string unit, double log_every_s)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total),
      log_every_s_(log_every_s), tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
  if (!finished_ && tty_) std::fputc('\n', stderr);
}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Progress::rate() const {
  double e = elapsed_s();
  return e > 0 ? double(done_) / e : 0.0;
}

void Progress::advance(int64_t n) {
  done_ += n;
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - last_).count();
  if (since >= (tty_ ? 0.25 : log_every_s_)) {
    last_ = now;
    report(false);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  report(true);
}

void Progress::report(bool final) {
  double r = rate();
  double eta = r > 0 && total_ > 0 ? double(total_ - done_) / r : -1;
  char line[256];
  if (total_ > 0)
    std::snprintf(line, sizeof line, "%s: %ld/%ld %s (%.1f%%), %.1f %s/s, %s %s",
                  label_.c_str(), long(done_), long(total_), unit_.c_str(),
                  100.0 * double(done_) / double(total_), r, unit_.c_str(),
                  final ? "took" : "ETA",
                  format_duration(final ? elapsed_s() : eta).c_str());
  else
    std::snprintf(line, sizeof line, "%s: %ld %s, %.1f %s/s", label_.c_str(), long(done_),
                  unit_.c_str(), r, unit_.c_str());
  std::string text = line;
  if (!status_.empty()) text += ", " + status_;
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", text.c_str(), final ? "\n" : "");
    std::fflush(stderr);
  } else {
    spdlog::info("{}", text);
  }
}

}  // namespace mg
