// BVH -> RawClip: FK, joint map, metres, 20 fps; the folder reader with side captions.
#include "dataprep/bvh/bvh_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "dataprep/layout/caption_side_file.h"
#include "dataprep/motion/resample.h"

namespace mg {
namespace {

constexpr double kTargetFps = 20.0;  // HumanML3D rate (docs/motion-representation.md#conventions)

// (F, 22, 3) mapped positions in metres at the source rate.
std::vector<double> mapped_positions(const BvhMotion& m, const BvhSkeletonMap& map,
                                     double scale) {
  const std::vector<double> g = bvh_global_positions(m);
  const size_t J = m.joints.size();
  std::vector<double> out(static_cast<size_t>(m.frames) * 22 * 3);
  for (int64_t f = 0; f < m.frames; ++f)
    for (int j = 0; j < 22; ++j) {
      const BvhJointSource& s = map.sources[j];
      const double* pa = &g[(f * J + s.a) * 3];
      const double* pb = &g[(f * J + s.b) * 3];
      for (int c = 0; c < 3; ++c)
        out[(f * 22 + j) * 3 + c] = ((1 - s.w) * pa[c] + s.w * pb[c]) * scale;
    }
  return out;
}

}  // namespace

std::vector<double> bvh_to_smpl22(const BvhMotion& m, double scale, int64_t* frames) {
  const BvhSkeletonMap map = map_bvh_skeleton(m);
  if (m.frames < 1) throw bad_input("the BVH has no frames").file(m.path).field("MOTION");
  if (scale < 0 || !std::isfinite(scale))
    throw bad_input("scale must be positive (0 = the skeleton's default)").file(m.path);
  const std::vector<double> src = mapped_positions(m, map, scale > 0 ? scale : map.default_scale);
  return resample_positions(src, m.frames, 22, snapped_frame_rate(1.0 / m.frame_time), kTargetFps, frames);
}

RawClip read_bvh_clip(const std::string& path, double scale) {
  const BvhMotion m = read_bvh(path);
  RawClip clip;
  clip.id = std::filesystem::path(path).stem().string();
  clip.joints = 22;
  clip.positions = bvh_to_smpl22(m, scale, &clip.frames);
  clip.source_file = path;
  return clip;
}

// Sorted *.bvh files of opts.dir; throws for a missing folder or one without BVH files.
static std::vector<std::string> list_bvh_files(const BvhOptions& opts) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (opts.dir.empty() || !fs::is_directory(opts.dir, ec))
    throw bad_input("BVH folder does not exist").file(opts.dir.empty() ? "<empty>" : opts.dir)
        .field("data.bvh.dir");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(opts.dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
  if (ec) throw bad_input("cannot list the BVH folder: " + ec.message()).file(opts.dir);
  if (files.empty())
    throw bad_input("no *.bvh files in the folder").file(opts.dir).field("data.bvh.dir");
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> bvh_input_files(const BvhOptions& opts) {
  std::vector<std::string> files = list_bvh_files(opts);
  if (!opts.captions.empty()) files.push_back(opts.captions);
  return files;
}

std::vector<RawClip> read_bvh_dir(const BvhOptions& opts) {
  const std::vector<std::string> files = list_bvh_files(opts);
  std::map<std::string, std::vector<Caption>> captions;
  if (!opts.captions.empty()) captions = read_caption_side_file(opts.captions);
  std::vector<RawClip> clips;
  for (const std::string& f : files) {
    clips.push_back(read_bvh_clip(f, opts.scale));
    auto it = captions.find(clips.back().id);
    if (it != captions.end()) {
      clips.back().captions = std::move(it->second);
      captions.erase(it);
    }
  }
  if (!captions.empty())
    throw bad_input("caption stem '" + captions.begin()->first + "' has no " +
                    captions.begin()->first + ".bvh in " + opts.dir)
        .file(opts.captions).field("data.bvh.captions")
        .hint("caption lines are '<file stem>#<caption>'");
  return clips;
}

}  // namespace mg
