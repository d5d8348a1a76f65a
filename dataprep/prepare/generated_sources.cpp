// Sources that deliver RawClips on the 22-joint target skeleton at 20 fps: BVH files and
// the synthetic generator; plus mirror copies and the target offsets for retargeting.
#include <filesystem>
#include <set>

#include "core/error.h"
#include "dataprep/bvh/bvh_reader.h"
#include "dataprep/layout/split_lists.h"
#include "dataprep/motion/mirror.h"
#include "dataprep/npy/npy.h"
#include "dataprep/prepare/caption_mirror.h"
#include "dataprep/prepare/prepare_source.h"
#include "dataprep/synthetic/synthetic.h"

namespace mg {

std::vector<std::array<double, 3>> resolve_target_offsets(const PrepareOptions& opts,
                                                          const Skeleton& sk) {
  if (opts.target_file.empty()) {
    if (sk.name == "humanml3d") return humanml3d_target_offsets();
    throw bad_input("KIT-ML joints need a target skeleton frame").field("data.target_file")
        .hint("the KIT target 03950 is not public: set data.target_file to a (21, 3) .npy frame, "
              "or use data.input: features");
  }
  NpyArray a = read_npy_real(opts.target_file, "the target skeleton frame (metres)");
  if (a.shape.size() != 2 || a.shape[1] != 3 || a.shape[0] < sk.joints)
    throw bad_input("target frame must be (>= " + std::to_string(sk.joints) + ", 3)")
        .file(opts.target_file).field("shape");
  std::vector<double> frame(a.data.begin(), a.data.begin() + sk.joints * 3);
  return target_offsets(sk, frame);
}

void add_mirror_copies(PreparedSource& src) {
  std::set<std::string> have;
  for (const RawClip& c : src.raw) have.insert(c.id);
  const size_t n = src.raw.size();
  src.raw.reserve(2 * n);  // no reallocation while src.raw[i] is referenced below
  std::map<std::string, std::string> twin_of;  // new M id -> base id
  for (size_t i = 0; i < n; ++i) {
    const RawClip& c = src.raw[i];
    const std::string mid = mirrored_id(c.id);
    if (have.count(mid)) continue;
    RawClip m = c;
    m.id = mid;
    mirror_joints(m.positions.data(), m.frames, m.joints);
    m.captions = mirror_captions(c.captions);
    twin_of[mid] = c.id;
    src.raw.push_back(std::move(m));
  }
  for (auto& [name, ids] : src.splits) {
    std::set<std::string> listed(ids.begin(), ids.end());
    std::vector<std::string> added;
    for (const std::string& id : ids)
      if (twin_of.count(mirrored_id(id)) && !listed.count(mirrored_id(id))) added.push_back(mirrored_id(id));
    ids.insert(ids.end(), added.begin(), added.end());
  }
}

PreparedSource load_bvh_source(const PrepareOptions& opts) {
  if (opts.bvh.dir.empty()) throw bad_input("data.source: bvh needs a folder").field("data.bvh.dir");
  PreparedSource src;
  src.dataset = "bvh";
  src.skeleton = &humanml3d_skeleton();
  src.offsets = resolve_target_offsets(opts, *src.skeleton);
  src.raw = read_bvh_dir(opts.bvh);
  // Split lists beside the BVH files, as in the HumanML3D layout; otherwise all train.
  if (std::filesystem::exists(opts.bvh.dir + "/train.txt")) {
    src.splits = read_split_lists(opts.bvh.dir);
  } else {
    for (const std::string& name : split_names()) src.splits[name] = {};
    for (const RawClip& c : src.raw) src.splits["train"].push_back(c.id);
  }
  if (opts.mirror) add_mirror_copies(src);
  return src;
}

PreparedSource load_synthetic_source(const PrepareOptions& opts) {
  PreparedSource src;
  src.dataset = "synthetic";
  src.skeleton = &humanml3d_skeleton();
  src.offsets = resolve_target_offsets(opts, *src.skeleton);
  SyntheticDataset d = generate_synthetic_dataset(opts.synthetic);
  src.raw = std::move(d.clips);
  src.splits = std::move(d.splits);
  if (opts.mirror) add_mirror_copies(src);
  return src;
}

}  // namespace mg
