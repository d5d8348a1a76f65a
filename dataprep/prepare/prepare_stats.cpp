#include "dataprep/prepare/prepare_stats.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "core/error.h"
#include "dataprep/motion/statistics.h"
#include "dataprep/npy/npy.h"

namespace mg {

namespace {

std::vector<float> to_float(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

std::vector<float> load_vector(const std::string& path, int dim, bool positive) {
  std::vector<int64_t> shape;
  std::vector<float> v = read_npy_f32(path, &shape);
  if (shape.size() != 1 || shape[0] != dim)
    throw bad_input("expected shape (" + std::to_string(dim) + ",) for " + std::to_string(dim) +
                    "-dim features")
        .file(path).field("shape");
  for (int d = 0; d < dim; ++d)
    if (!std::isfinite(v[d]) || (positive && !(v[d] > 0)))
      throw bad_input(std::string("value ") + std::to_string(v[d]) +
                      (positive ? " is not a positive finite std" : " is not finite"))
          .file(path).row(d);
  return v;
}

FeatureStats compute_dataset_stats(const MotionsFile& m) {
  FeatureStatsAccumulator acc(m.feature_dim);
  for (int64_t i = 0; i < m.clips(); ++i) acc.add_clip(m.clip_features(i), m.rows(i));
  return acc.finish();
}

}  // namespace

void fill_statistics(const PrepareOptions& opts, MotionsFile& m) {
  const bool from_files = !opts.mean_file.empty();
  if (from_files) {
    m.mean = load_vector(opts.mean_file, m.feature_dim, false);
    m.std = load_vector(opts.std_file, m.feature_dim, true);
  }
  FeatureStats ds;
  try {
    ds = compute_dataset_stats(m);
  } catch (Error& e) {
    if (!from_files)
      throw e.hint("too few or too uniform clips for Mean/Std; set data.mean_file and data.std_file");
    // Only the informational conventions are affected: derive them from the given files.
    spdlog::warn("prepare: cannot compute dataset statistics ({}); storing the given files", e.what());
    ds.mean.assign(m.mean.begin(), m.mean.end());
    ds.std.assign(m.std.begin(), m.std.end());
  }
  FeatureStats meta = meta_statistics(ds);
  m.mean_dataset = to_float(ds.mean);
  m.std_dataset = to_float(ds.std);
  m.mean_meta = to_float(meta.mean);
  m.std_meta = to_float(meta.std);
  if (from_files) {
    m.stats = "file";
  } else {
    m.stats = opts.stats;
    m.mean = opts.stats == "meta" ? m.mean_meta : m.mean_dataset;
    m.std = opts.stats == "meta" ? m.std_meta : m.std_dataset;
  }
}

}  // namespace mg
