#pragma once
// Reading a metrics.csv (the trainers' per-step log, docs/formats.md) by column name.
#include <map>
#include <string>
#include <vector>

namespace mg::test {

// The rows of the CSV at `path`, each a map from column name to value; an empty cell is
// NaN; no rows when the file is absent. A row with another cell count than the header
// is a test failure.
std::vector<std::map<std::string, double>> read_metrics_csv(const std::string& path);

}  // namespace mg::test
