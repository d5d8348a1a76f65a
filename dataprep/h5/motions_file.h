#pragma once
// motions.h5 (written by `prepare`, read by vqvae-train, tokenize, instruct, evaluate).
// Layout, version 1 (docs/formats.md#motionsh5):
//   attrs  format="motiongpt.motions", version=1, dataset, fps, joints, feature_dim,
//          stats ("dataset"|"meta"|"file": which statistics /mean,/std hold),
//          inputs_sha256 (JSON object path -> sha256), config,
//          motiongpt_version (the build that wrote it, core/build_info.h)
//   /ids                 (N) vlen utf-8; mirrored ids keep the `M` prefix
//   /features            (sumR, D) float32, chunked
//   /offsets             (N+1) int64; clip i is rows [offsets[i], offsets[i+1])
//   /mean, /std          (D) float32 — the statistics chosen by `stats`
//   /mean_dataset, /std_dataset, /mean_meta, /std_meta  (D) float32 — both conventions
//   /captions/text       (C) vlen utf-8
//   /captions/tokens     (C) vlen utf-8 ("word/POS ..." or "")
//   /captions/motion     (C) int32 index into /ids
//   /captions/start, /captions/end   (C) float64 seconds (0,0 = whole clip)
//   /splits/train, /splits/val, /splits/test   int32 indices into /ids
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mg {

struct MotionsFile {
  std::string dataset;     // humanml3d | kit | bvh | synthetic
  double fps = 20;
  int joints = 22;
  int feature_dim = 263;
  std::string stats = "dataset";
  std::vector<std::string> ids;
  std::vector<float> features;          // (sumR, D)
  std::vector<int64_t> offsets;         // (N+1)
  std::vector<float> mean, std;         // (D) selected convention
  std::vector<float> mean_dataset, std_dataset, mean_meta, std_meta;
  std::vector<std::string> caption_text, caption_tokens;
  std::vector<int32_t> caption_motion;
  std::vector<double> caption_start, caption_end;
  std::map<std::string, std::vector<int32_t>> splits;  // train / val / test
  std::map<std::string, std::string> inputs_sha256;    // input path -> sha256
  std::string config_yaml;                              // resolved config that made it

  int64_t clips() const { return int64_t(ids.size()); }
  int64_t rows(int64_t clip) const { return offsets[clip + 1] - offsets[clip]; }
  const float* clip_features(int64_t clip) const { return features.data() + offsets[clip] * feature_dim; }
};

// Writes atomically (`path.partial` then rename). Validates consistency first.
void write_motions(const std::string& path, const MotionsFile& m);
// Reads and validates (format, version, shapes, offsets monotone, indices in range);
// throws mg::Error (BadInput) naming the file and the dataset on any problem.
MotionsFile read_motions(const std::string& path);
// The same without /features (left empty): ids, offsets, statistics, captions, splits —
// megabytes at HumanML3D size where the features are gigabytes. For the readers that
// need the statistics or the captions, or a few clips' rows (MotionRowsReader).
MotionsFile read_motions_index(const std::string& path);

// Feature rows of single clips, read from the open file as asked (tokenize, the
// evaluation's items): memory holds those rows, not the file's.
class H5File;
class MotionRowsReader {
 public:
  // Opens `path`; /features must be (offsets[N], D) of `index` (read_motions_index of it).
  MotionRowsReader(const std::string& path, const MotionsFile& index);
  ~MotionRowsReader();
  // Rows [start, start + count) of clip `clip`, (count, D) float32.
  std::vector<float> rows(int64_t clip, int64_t start, int64_t count) const;
  std::vector<float> clip(int64_t clip) const;

 private:
  std::unique_ptr<H5File> file_;
  const MotionsFile& index_;
};

// One clip, read without loading the other clips' features (for `export`, generation
// and evaluation tools). Header attributes are checked as read_motions does.
struct MotionClip {
  std::string id;
  std::string dataset;
  double fps = 20;
  int joints = 22;
  int feature_dim = 263;
  int64_t rows = 0;
  std::vector<float> features;  // (rows, feature_dim)
};
// Throws mg::Error (BadInput) naming the file and the id when it is not in /ids.
MotionClip read_motion_clip(const std::string& path, const std::string& id);

}  // namespace mg
