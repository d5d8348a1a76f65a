#include "dataprep/prepare/extraction.h"

#include <algorithm>
#include <mutex>

#include "core/error.h"
#include "core/parallel_for.h"
#include "core/progress.h"
#include "dataprep/motion/features.h"

namespace mg {

int64_t fill_features(PreparedSource& src, const ClipPlan& plan, int threads, float* features) {
  const int D = src.skeleton->feature_dim;
  const int64_t n = int64_t(plan.clips.size());
  const bool extract = !src.raw.empty();
  Progress progress(extract ? "prepare: extract" : "prepare: copy", n, "clips");
  std::mutex progress_mu;
  int64_t frames = 0;
  parallel_for(n, threads, [&](int64_t k) {
    const PlannedClip& pc = plan.clips[size_t(k)];
    float* out = features + plan.offsets[size_t(k)] * D;
    if (extract) {
      RawClip& c = src.raw[pc.source];
      ExtractedMotion e;
      try {
        e = extract_features(c.positions, c.frames, *src.skeleton, src.offsets, c.id);
      } catch (Error& err) {
        if (err.file_path().empty() && !c.source_file.empty()) err.file(c.source_file);
        throw;
      }
      if (e.rows != pc.rows || e.dim != D)
        throw internal_error("extract_features returned " + std::to_string(e.rows) + " x " +
                             std::to_string(e.dim) + " for clip " + c.id + ", planned " +
                             std::to_string(pc.rows) + " x " + std::to_string(D));
      std::copy(e.features.begin(), e.features.end(), out);
      std::vector<double>().swap(c.positions);  // no longer needed: bound peak memory
    } else {
      const FeatureClip& f = src.given[pc.source];
      std::copy(f.features.begin(), f.features.end(), out);
    }
    std::lock_guard<std::mutex> lock(progress_mu);
    frames += extract ? pc.rows + 1 : 0;
    progress.advance();
  });
  progress.finish();
  return frames;
}

}  // namespace mg
