#pragma once
// metrics.csv of a fine-tuning run, one row per optimizer step (rank 0 writes it):
//   step,loss,val_loss,lr,grad_norm,tokens_per_s,elapsed_s,step_s,allreduce_s
// step counts completed steps (1-based); val_loss is empty on steps without validation.
// Numbers are written with 9 significant digits (float round-trip), so the loss, lr and
// grad_norm columns of a resumed run equal an uninterrupted run's byte for byte; the
// time columns naturally differ.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace mg {

struct MetricsRow {
  int64_t step = 0;
  double loss = 0, lr = 0, grad_norm = 0;
  std::optional<double> val_loss;
  double tokens_per_s = 0, elapsed_s = 0, step_s = 0, allreduce_s = 0;
};

class MetricsLog {
 public:
  // Opens `path` for appending. With resume_step >= 0 the file is first cut to the rows
  // with step <= resume_step (rows of steps lost after the last checkpoint go; the cut
  // is atomic). A fresh run (resume_step < 0) starts a new file with the header.
  MetricsLog(const std::string& path, int64_t resume_step);
  ~MetricsLog();
  MetricsLog(const MetricsLog&) = delete;
  MetricsLog& operator=(const MetricsLog&) = delete;

  // Appends and flushes one row (a killed run loses at most the row being written).
  void append(const MetricsRow& row);

  static const char* header();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace mg
