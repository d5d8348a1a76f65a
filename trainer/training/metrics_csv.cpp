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

std::vector<double> MetricsTable::column(const std::string& name) const {
  std::vector<double> v;
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name)
      for (const auto& row : rows) v.push_back(row[c]);
  return v;
}

MetricsTable read_metrics_csv(const std::string& path) {
  const std::string text = read_file(path);
  MetricsTable t;
  auto cells_of = [](const std::string& line) {
    std::vector<std::string> cells(1);
    for (char ch : line) {
      if (ch == ',') cells.emplace_back();
      else cells.back() += ch;
    }
    return cells;
  };
  size_t pos = 0;
  int64_t line_no = 0;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // torn last line
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (line_no == 1) {
      t.columns = cells_of(line);
      if (t.columns.empty() || t.columns[0] != "step")
        throw bad_input("the header does not start with 'step'").file(path).row(0);
      continue;
    }
    const std::vector<std::string> cells = cells_of(line);
    if (cells.size() != t.columns.size())
      throw bad_input(std::to_string(cells.size()) + " cells for " + std::to_string(t.columns.size()) + " columns")
          .file(path).row(line_no - 2);
    std::vector<double> row;
    for (size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].empty()) {
        row.push_back(NAN);
        continue;
      }
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (end != cells[c].c_str() + cells[c].size())
        throw bad_input("'" + cells[c] + "' is not a number").file(path).field(t.columns[c]).row(line_no - 2);
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
  }
  if (t.columns.empty()) throw bad_input("no header line").file(path);
  return t;
}

}  // namespace mg
