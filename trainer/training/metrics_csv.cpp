#include "trainer/training/metrics_csv.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_writer.h"

namespace mg {

namespace {

// The rows of an existing file with step <= last; "" when its header is not `header`.
std::string kept_rows(const std::string& path, const std::string& header, int64_t last) {
  std::istringstream in(read_file(path));
  std::string line, out;
  std::getline(in, line);
  if (line != header) {
    spdlog::warn("{}: its columns differ from this run's; starting it over", path);
    return "";
  }
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no trailing newline: the write was cut
    const size_t comma = line.find(',');
    char* end = nullptr;
    const long long step = std::strtoll(line.c_str(), &end, 10);
    if (comma == std::string::npos || end != line.c_str() + comma) continue;
    if (step <= last) out += line + "\n";
  }
  return out;
}

}  // namespace

MetricsCsv::MetricsCsv(const std::string& path, std::vector<std::string> columns, int64_t resume_step)
    : path_(path), columns_(std::move(columns)) {
  if (columns_.empty() || columns_[0] != "step") throw internal_error("metrics.csv columns must start with step");
  std::string content = header() + "\n";
  std::error_code ec;
  if (resume_step >= 0 && std::filesystem::exists(path, ec)) content += kept_rows(path, header(), resume_step);
  write_file_atomically(path, content);
  file_ = std::make_unique<FileWriter>(path, FileWriter::Mode::Append);
}

MetricsCsv::~MetricsCsv() = default;

std::string MetricsCsv::header() const {
  std::string h;
  for (const auto& c : columns_) h += (h.empty() ? "" : ",") + c;
  return h;
}

void MetricsCsv::append(const std::vector<std::optional<double>>& values) {
  if (values.size() != columns_.size())
    throw internal_error("metrics row has " + std::to_string(values.size()) + " values for " +
                         std::to_string(columns_.size()) + " columns");
  std::string line;
  char buf[40];
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) line += ',';
    if (values[i] && std::isfinite(*values[i])) {
      std::snprintf(buf, sizeof buf, "%.9g", *values[i]);
      line += buf;
    } else if (values[i]) {
      line += std::isnan(*values[i]) ? "nan" : (*values[i] > 0 ? "inf" : "-inf");
    }
  }
  line += '\n';
  file_->write(line);
}

}  // namespace mg
