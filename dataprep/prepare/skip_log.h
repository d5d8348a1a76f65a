#pragma once
// Counted warnings of `prepare`: where the dataset convention is to skip (an id listed
// in a split without a motion file, a clip outside the length filter, NaN frames, a
// segment caption too short), the clip or caption is dropped and counted per reason,
// with the first few examples kept for the log.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mg {

class SkipLog {
 public:
  // `reason` groups the count ("no motion file"), `example` names the clip / file.
  void add(const std::string& reason, const std::string& example);
  int64_t count(const std::string& reason) const;
  int64_t total() const;
  // One line per reason: "3 x no motion file (e.g. 000001, 000002, 000017)".
  std::vector<std::string> lines() const;
  // spdlog::warn of every line, prefixed with `what` ("clips skipped").
  void log(const std::string& what) const;

 private:
  static constexpr size_t kExamples = 3;
  struct Entry {
    int64_t count = 0;
    std::vector<std::string> examples;
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace mg
