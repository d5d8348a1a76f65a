#pragma once
// metrics.csv of a training run (rank 0 writes it): a header of the recipe's columns,
// the first being "step" (completed optimizer steps, 1-based), then one row per logged
// step. Numbers are written with 9 significant digits (float round-trip), so the loss
// and lr columns of a resumed run equal an uninterrupted run's byte for byte; empty
// cells are values not measured at that step (validation columns between validations).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mg {

class FileWriter;

class MetricsCsv {
 public:
  // Opens `path` for appending. With resume_step >= 0 the file is first cut to its rows
  // with step <= resume_step (rows of steps lost after the last checkpoint go, and a torn
  // last line; the cut is atomic); a file whose header differs from `columns` starts
  // over. A fresh run (resume_step < 0) starts a new file with the header.
  MetricsCsv(const std::string& path, std::vector<std::string> columns, int64_t resume_step);
  ~MetricsCsv();
  MetricsCsv(const MetricsCsv&) = delete;
  MetricsCsv& operator=(const MetricsCsv&) = delete;

  // Appends one row, values in column order, with one write (a killed run loses at most
  // the row being written). mg::Error (Internal) on a wrong number of values; a failed
  // write is an io_error naming the file.
  void append(const std::vector<std::optional<double>>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  std::string header() const;

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::unique_ptr<FileWriter> file_;
};

// A metrics.csv as read back (for curves): the header's columns and one row of values
// per line, NaN for an empty cell. A torn last line (no newline: a killed run) is
// skipped; any other malformed line is mg::Error (BadInput) naming the file, row and
// column.
struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  // The column's values (NaN where empty); empty when there is no such column.
  std::vector<double> column(const std::string& name) const;
};
MetricsTable read_metrics_csv(const std::string& path);

}  // namespace mg
