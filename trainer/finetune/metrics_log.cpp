#include "trainer/finetune/metrics_log.h"

#include <cerrno>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mg {

const char* MetricsLog::header() {
  return "step,loss,val_loss,lr,grad_norm,tokens_per_s,elapsed_s,step_s,allreduce_s";
}

namespace {

// The rows of an existing file with step <= last (a torn last line is dropped).
std::string kept_rows(const std::string& path, int64_t last) {
  std::string out = std::string(MetricsLog::header()) + "\n";
  if (!std::filesystem::exists(path)) return out;
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (in.eof()) break;   // no trailing newline: the write was cut
    size_t comma = line.find(',');
    if (comma == std::string::npos) continue;
    int64_t step = 0;
    try {
      step = std::stoll(line.substr(0, comma));
    } catch (...) {
      continue;
    }
    if (step <= last) out += line + "\n";
  }
  return out;
}

}  // namespace

MetricsLog::MetricsLog(const std::string& path, int64_t resume_step) : path_(path) {
  write_file_atomically(path, resume_step >= 0 ? kept_rows(path, resume_step)
                                               : std::string(header()) + "\n");
  file_ = std::fopen(path.c_str(), "a");
  if (!file_) throw bad_input("cannot open for appending").file(path);
}

MetricsLog::~MetricsLog() {
  if (file_) std::fclose(file_);
}

void MetricsLog::append(const MetricsRow& r) {
  char val[32] = "";
  if (r.val_loss) std::snprintf(val, sizeof val, "%.9g", *r.val_loss);
  const int n = std::fprintf(file_, "%lld,%.9g,%s,%.9g,%.9g,%.1f,%.3f,%.4f,%.5f\n",
                             static_cast<long long>(r.step), r.loss, val, r.lr, r.grad_norm,
                             r.tokens_per_s, r.elapsed_s, r.step_s, r.allreduce_s);
  if (n < 0 || std::fflush(file_) != 0) throw io_error("cannot append a row", path_, errno);
}

}  // namespace mg
