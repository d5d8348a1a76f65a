#pragma once
// What evaluator-train reads, checked before any compute: motions.h5 (features
// normalized in place with its /mean and /std), the caption pairs of each split, the
// train clips long enough for a movement window, and the word vocabulary.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/motions_file.h"
#include "trainer/evaluator/text_features.h"
#include "trainer/evaluator/text_motion_pairs.h"

namespace mg {

struct EvaluatorTrainJob;

// R-Precision pool size of the evaluator's own scores (the reference's batch).
constexpr int kRetrievalPool = 32;

struct EvaluatorData {
  MotionsFile motions;
  std::string motions_sha256;
  std::vector<TextMotionPair> train, val, test;
  std::vector<int64_t> window_clips, window_rows;  // train clips with >= movement_window rows
  WordVectors vocab;        // GloVe's, or the train captions' words with initial vectors
  bool learn_words = true;  // vectors are trained (no GloVe given)
};

// mg::Error (BadInput) naming the file and field on any problem, e.g. a val or test split
// with fewer than 32 distinct motions (one R-Precision pool).
EvaluatorData load_evaluator_data(const EvaluatorTrainJob& job);

// The first pair of each motion, in a seeded shuffled order: the pools of an R-Precision
// score hold distinct motions in random order.
std::vector<int64_t> evaluation_order(const std::vector<TextMotionPair>& pairs, uint64_t seed);

// Rows `range` of clip `motion` back in feature units (motions normalized in place).
std::vector<float> raw_rows(const MotionsFile& normalized, int64_t motion, const RowRange& range);

}  // namespace mg
