#pragma once
// Feature normalization statistics (docs/motion-representation.md#statistics).
// Dataset statistics: column mean and population std (ddof 0) over all rows of all
// clips, the std replaced by its average within each of the 7 groups; clips with a
// non-finite value are skipped. Meta ("evaluator") statistics: the dataset std divided
// by feat_bias² = 25 on the root groups [0], [1, 2], [3] and the contact group.
#include <cstdint>
#include <vector>

namespace mg {

struct FeatureStats {
  std::vector<double> mean;   // (D)
  std::vector<double> std;    // (D), constant within each group
  int64_t rows = 0;           // rows that went into them
  int64_t clips = 0;          // clips used
  int64_t skipped_clips = 0;  // clips skipped for non-finite values
};

// Streaming accumulator: feed clips one by one (prepare does), then finish().
// Per clip it forms the clip's mean and sum of squared deviations in double and merges
// them (Chan et al.), so the result does not depend on how many rows a clip has.
class FeatureStatsAccumulator {
 public:
  explicit FeatureStatsAccumulator(int dim);

  // features (rows, dim). Returns false (and counts a skip) when the clip contains a NaN
  // or Inf, as cal_mean_variance does for 007975; rows == 0 is accepted and adds nothing.
  bool add_clip(const float* features, int64_t rows);

  int64_t rows() const { return rows_; }
  int64_t clips() const { return clips_; }
  int64_t skipped_clips() const { return skipped_; }

  // Throws mg::Error (BadInput) if no row was accumulated, or if a whole group has zero
  // spread (its std would be 0 and normalization would divide by zero).
  FeatureStats finish() const;

 private:
  int dim_;
  int64_t rows_ = 0, clips_ = 0, skipped_ = 0;
  std::vector<double> mean_;   // (dim) running mean
  std::vector<double> m2_;     // (dim) running sum of squared deviations
  std::vector<double> clip_mean_, clip_m2_;  // (dim) scratch
};

// Dataset statistics of a whole set of clips in memory (same as the accumulator).
FeatureStats dataset_statistics(const std::vector<const float*>& clips,
                                const std::vector<int64_t>& rows, int dim);

// Meta statistics (docs/motion-representation.md#meta-convention): mean unchanged, std /
// (feat_bias²) on dims 0-3 and contacts.
FeatureStats meta_statistics(const FeatureStats& dataset, double feat_bias = 5.0);

// z = (x - mean) / std in double, stored as float; in place on (rows, dim).
// Throws mg::Error (BadInput) if mean/std do not have dim entries or a std is not > 0.
void normalize_features(float* features, int64_t rows, int dim,
                        const std::vector<double>& mean, const std::vector<double>& std);
// x = z * std + mean in double, stored as float; in place.
void denormalize_features(float* features, int64_t rows, int dim,
                          const std::vector<double>& mean, const std::vector<double>& std);

}  // namespace mg
