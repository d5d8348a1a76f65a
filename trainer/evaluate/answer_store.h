#pragma once
// Preemptible evaluation (docs/method.md#preemptible-evaluation): the answers of each
// finished part of an evaluation (a repeat, or one task's MultiModality generations) are
// kept in <output>/partial/<part>.json, written atomically by rank 0. A run that finds a
// part there with the same fingerprint reads its answers instead of generating them, so
// a stopped evaluation continues where it stopped and, answers being all the report is
// computed from, gives the report of an uninterrupted run. A part written with other
// settings (another fingerprint) is ignored and overwritten.
#include <optional>
#include <string>
#include <vector>

#include "trainer/evaluate/answer_source.h"

namespace mg {

class AnswerStore {
 public:
  // An empty `dir` stores nothing (load finds nothing, save does nothing).
  AnswerStore(std::string dir, std::string fingerprint) : dir_(std::move(dir)), fingerprint_(std::move(fingerprint)) {}

  // The answers of `part`, if a file with this fingerprint and `prompts` answers is there.
  // A damaged file is an mg::Error (BadInput) naming it and the field.
  std::optional<std::vector<Answer>> load(const std::string& part, size_t prompts) const;
  void save(const std::string& part, const std::vector<Answer>& answers) const;
  // Removes the folder once the report is written.
  void remove_all() const;
  std::string path_of(const std::string& part) const;

 private:
  std::string dir_, fingerprint_;
};

}  // namespace mg
