// BVH -> RawClip: FK, joint map, metres, 20 fps; the folder reader with side captions.
#include "dataprep/bvh/bvh_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "dataprep/layout/caption_side_file.h"

namespace mg {
namespace {

constexpr double kTargetFps = 20.0;  // HumanML3D rate (docs/motion-representation.md#conventions)

// The file's frame rate: 1/frame_time, snapped to an integer within 0.1% (CMU writes
// 0.0083333 for 1/120).
double source_fps(double frame_time) {
  const double fps = 1.0 / frame_time;
  const double rounded = std::round(fps);
  return rounded > 0 && std::fabs(fps - rounded) <= 1e-3 * rounded ? rounded : fps;
}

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
  const double fps = source_fps(m.frame_time);
  const double duration = static_cast<double>(m.frames - 1) / fps;
  const int64_t T = static_cast<int64_t>(std::floor(duration * kTargetFps + 1e-9)) + 1;
  std::vector<double> out(static_cast<size_t>(T) * 66);
  for (int64_t k = 0; k < T; ++k) {
    const double s = static_cast<double>(k) * fps / kTargetFps;  // source frame position
    const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(std::floor(s + 1e-9)), m.frames - 1);
    const int64_t i1 = std::min<int64_t>(i0 + 1, m.frames - 1);
    const double w = std::clamp(s - static_cast<double>(i0), 0.0, 1.0);
    for (int c = 0; c < 66; ++c)
      out[k * 66 + c] = (1 - w) * src[i0 * 66 + c] + w * src[i1 * 66 + c];
  }
  *frames = T;
  return out;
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
