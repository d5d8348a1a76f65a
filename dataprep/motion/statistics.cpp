// Statistics (docs/motion-representation.md#statistics): dataset Mean/Std (population std,
// group-averaged, NaN clips skipped), the meta convention (/25 on root and contact groups),
// normalize / denormalize.
#include "dataprep/motion/statistics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "dataprep/motion/feature_layout.h"

namespace mg {

FeatureStatsAccumulator::FeatureStatsAccumulator(int dim)
    : dim_(dim), mean_(dim, 0.0), m2_(dim, 0.0), clip_mean_(dim), clip_m2_(dim) {
  FeatureLayout::for_dim(dim);  // validates the width
}

bool FeatureStatsAccumulator::add_clip(const float* f, int64_t rows) {
  const int64_t n = rows * dim_;
  for (int64_t i = 0; i < n; ++i)
    if (!std::isfinite(f[i])) {
      ++skipped_;
      return false;
    }
  if (rows == 0) return true;
  std::fill(clip_mean_.begin(), clip_mean_.end(), 0.0);
  std::fill(clip_m2_.begin(), clip_m2_.end(), 0.0);
  for (int64_t t = 0; t < rows; ++t)
    for (int d = 0; d < dim_; ++d) clip_mean_[d] += f[t * dim_ + d];
  for (int d = 0; d < dim_; ++d) clip_mean_[d] /= double(rows);
  for (int64_t t = 0; t < rows; ++t)
    for (int d = 0; d < dim_; ++d) {
      const double e = f[t * dim_ + d] - clip_mean_[d];
      clip_m2_[d] += e * e;
    }
  // Chan et al. merge of (rows_, mean_, m2_) with the clip's (rows, mean, m2).
  const double na = double(rows_), nb = double(rows), n_ab = na + nb;
  for (int d = 0; d < dim_; ++d) {
    const double delta = clip_mean_[d] - mean_[d];
    mean_[d] += delta * nb / n_ab;
    m2_[d] += clip_m2_[d] + delta * delta * na * nb / n_ab;
  }
  rows_ += rows;
  ++clips_;
  return true;
}

FeatureStats FeatureStatsAccumulator::finish() const {
  if (rows_ == 0)
    throw bad_input("no feature rows to compute Mean/Std from (" + std::to_string(skipped_) +
                    " clips skipped for NaN/Inf)");
  FeatureStats s;
  s.mean = mean_;
  s.std.assign(dim_, 0.0);
  s.rows = rows_;
  s.clips = clips_;
  s.skipped_clips = skipped_;
  const auto g = FeatureLayout::for_dim(dim_).group_starts();
  static const char* kNames[] = {"root yaw step", "root linear velocity", "root height", "ric",
                                 "rot", "vel", "contacts"};
  for (int k = 0; k < FeatureLayout::kGroups; ++k) {
    double sum = 0;
    for (int d = g[k]; d < g[k + 1]; ++d) sum += std::sqrt(m2_[d] / double(rows_));
    const double avg = sum / double(g[k + 1] - g[k]);
    if (!(avg > 0))
      throw bad_input(std::string("feature group '") + kNames[k] + "' (dims " +
                      std::to_string(g[k]) + "-" + std::to_string(g[k + 1] - 1) +
                      ") is constant over all " + std::to_string(rows_) +
                      " rows; its Std would be 0")
          .hint("the dataset is too small or degenerate to normalize");
    for (int d = g[k]; d < g[k + 1]; ++d) s.std[d] = avg;
  }
  return s;
}

FeatureStats dataset_statistics(const std::vector<const float*>& clips,
                                const std::vector<int64_t>& rows, int dim) {
  if (clips.size() != rows.size())
    throw internal_error("dataset_statistics: clips and rows differ in length");
  FeatureStatsAccumulator acc(dim);
  for (size_t i = 0; i < clips.size(); ++i) acc.add_clip(clips[i], rows[i]);
  return acc.finish();
}

FeatureStats meta_statistics(const FeatureStats& dataset, double feat_bias) {
  FeatureStats m = dataset;
  const FeatureLayout L = FeatureLayout::for_dim(int(dataset.std.size()));
  // Upstream divides in place by feat_bias twice (train and val datasets share the array).
  for (int d = 0; d < 4; ++d) m.std[d] = m.std[d] / feat_bias / feat_bias;
  for (int d = L.contacts; d < L.dim; ++d) m.std[d] = m.std[d] / feat_bias / feat_bias;
  return m;
}

namespace {

void check_stats(int dim, const std::vector<double>& mean, const std::vector<double>& std,
                 bool need_positive) {
  if (int(mean.size()) != dim || int(std.size()) != dim)
    throw bad_input("normalization statistics have " + std::to_string(mean.size()) + " / " +
                    std::to_string(std.size()) + " entries, features have " +
                    std::to_string(dim) + " columns")
        .field("mean/std");
  for (int d = 0; d < dim; ++d)
    if (!std::isfinite(mean[d]) || !std::isfinite(std[d]) || (need_positive && !(std[d] > 0)))
      throw bad_input("entry " + std::to_string(d) + " is not usable (mean " +
                      std::to_string(mean[d]) + ", std " + std::to_string(std[d]) + ")")
          .field("mean/std");
}

}  // namespace

void normalize_features(float* f, int64_t rows, int dim, const std::vector<double>& mean,
                        const std::vector<double>& std) {
  check_stats(dim, mean, std, true);
  for (int64_t t = 0; t < rows; ++t)
    for (int d = 0; d < dim; ++d)
      f[t * dim + d] = float((double(f[t * dim + d]) - mean[d]) / std[d]);
}

void denormalize_features(float* f, int64_t rows, int dim, const std::vector<double>& mean,
                          const std::vector<double>& std) {
  check_stats(dim, mean, std, false);
  for (int64_t t = 0; t < rows; ++t)
    for (int d = 0; d < dim; ++d)
      f[t * dim + d] = float(double(f[t * dim + d]) * std[d] + mean[d]);
}

}  // namespace mg
