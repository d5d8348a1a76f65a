#pragma once
// Progress of a long loop with rate and ETA. On a TTY it redraws one live line on
// stderr; otherwise it logs a line every `log_every_s` seconds through spdlog.
//   Progress p("prepare", clips.size(), "clips");
//   for (...) { ...; p.advance(); }
//   p.finish();
#include <chrono>
#include <cstdint>
#include <string>

namespace mg {

class Progress {
 public:
  Progress(std::string label, int64_t total, std::string unit, double log_every_s = 10.0);
  ~Progress();
  void advance(int64_t n = 1);
  // `n` units were found done already (a resumed run): the total shrinks, so the rate and
  // ETA count only the work this run does.
  void skip(int64_t n) { total_ -= n; }
  // Extra text shown after the rate (e.g. "loss 0.123").
  void set_status(std::string status) { status_ = std::move(status); }
  void finish();
  double elapsed_s() const;
  double rate() const;  // units per second so far

 private:
  void report(bool final);
  std::string label_, unit_, status_;
  int64_t total_, done_ = 0;
  double log_every_s_;
  bool tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace mg
