#pragma once
// The motion-token condition of each task (docs/method.md#tasks-and-conditions):
//   t2m        none
//   init       the first N codes (N = init_codes, 1 in the reference)
//   last       the last N codes (N = last_codes)
//   key        K codes, K uniform in [key_min, key_max], positions drawn uniformly
//              without replacement from 0..L-1 and kept in temporal order
//   inbetween  the first init_codes and the last last_codes codes
//   predict    the first round(f L) codes, f uniform in [predict_min, predict_max],
//              at least 1 and at most L - 1 (all of a one-code sequence)
//   predict_notext, inbetween_notext  as predict and inbetween
//   m2t        the whole sequence (the motion to caption)
// A sequence shorter than the request gives all it has (K and N are capped at L).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dataprep/h5/instructions_file.h"
#include "core/random.h"
#include "dataprep/instruct/instruct_options.h"

namespace mg {

// Sorted positions of the key codes of a sequence of `length` codes (length > 0).
std::vector<size_t> sample_key_positions(size_t length, int key_min, int key_max, SplitMix64& rng);

// Where the condition codes of `task` sit in a sequence of `length` codes (length > 0),
// in the order the prompt lists them. Only key and the predict tasks draw from `rng`.
std::vector<size_t> condition_positions(TaskKind task, size_t length, const InstructOptions& options,
                                        SplitMix64& rng);

// How an in-betweening condition divides into its first and its last pose: the first
// init_codes codes and the last last_codes codes of the motion (instruct.init_codes /
// last_codes), capped by the motion's length as choose_condition caps them.
struct ConditionSplit {
  int init_codes = 1;
  int last_codes = 1;
};
inline ConditionSplit condition_split(const InstructOptions& o) { return {o.init_codes, o.last_codes}; }

// The number of first codes a predict prompt gives of a sequence of `length` codes.
size_t predict_codes(size_t length, double min_fraction, double max_fraction, SplitMix64& rng);

// The condition codes of `task` for codes[0..length), length > 0. Only key and the
// predict tasks draw from `rng`.
std::vector<int16_t> choose_condition(TaskKind task, const int16_t* codes, size_t length,
                                      const InstructOptions& options, SplitMix64& rng);

}  // namespace mg
