#include "dataprep/prepare/skip_log.h"

#include <spdlog/spdlog.h>

namespace mg {

void SkipLog::add(const std::string& reason, const std::string& example) {
  Entry& e = entries_[reason];
  ++e.count;
  if (e.examples.size() < kExamples) e.examples.push_back(example);
}

int64_t SkipLog::count(const std::string& reason) const {
  auto it = entries_.find(reason);
  return it == entries_.end() ? 0 : it->second.count;
}

int64_t SkipLog::total() const {
  int64_t n = 0;
  for (const auto& [reason, e] : entries_) n += e.count;
  return n;
}

std::vector<std::string> SkipLog::lines() const {
  std::vector<std::string> out;
  for (const auto& [reason, e] : entries_) {
    std::string line = std::to_string(e.count) + " x " + reason + " (e.g. ";
    for (size_t i = 0; i < e.examples.size(); ++i) line += (i ? ", " : "") + e.examples[i];
    out.push_back(line + (e.count > int64_t(e.examples.size()) ? ", ...)" : ")"));
  }
  return out;
}

void SkipLog::log(const std::string& what) const {
  for (const std::string& line : lines()) spdlog::warn("prepare: {}: {}", what, line);
}

}  // namespace mg
