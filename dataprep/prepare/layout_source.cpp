// The HumanML3D / KIT-ML folder layout (docs/motion-representation.md#dataset-layout):
//   <root>/train.txt val.txt test.txt       split lists (the clips prepare reads)
//   <root>/joints/<id>.npy                  input: joints   (T, J, 3) <f4/<f8
//   <root>/new_joint_vecs/<id>.npy          input: features (R, D) <f4/<f8
//   <root>/texts/<id>.txt                   captions, or data.annotations (TMR JSON)
// Skipped with a counted warning (the loaders' convention): an id listed in a split
// without a motion file; a clip outside min_len <= R < max_len (checked before its
// captions are read, as upstream); NaN/Inf values; no captions at all. Fatal: a motion
// or caption entry that exists but cannot be read, a garbled file, a wrong shape.
#include <cmath>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/parallel_for.h"
#include "dataprep/layout/caption_file.h"
#include "dataprep/layout/file_probe.h"
#include "dataprep/layout/kit_annotations.h"
#include "dataprep/layout/split_lists.h"
#include "dataprep/motion/mirror.h"
#include "dataprep/npy/npy.h"
#include "dataprep/prepare/caption_mirror.h"
#include "dataprep/prepare/clip_plan.h"
#include "dataprep/prepare/prepare_source.h"

namespace mg {

namespace {

struct Layout {
  const PrepareOptions* opts;
  const Skeleton* sk;
  std::string motion_dir, texts_dir;
  std::set<std::string> on_disk;                     // ids with a motion file
  std::map<std::string, KitAnnotation> annotations;  // when data.annotations is set
};

// One wanted id after reading: a clip, or the reason it was skipped.
struct Loaded {
  std::string skip_reason, skip_example;
  RawClip raw;
  FeatureClip feat;
};

std::string base_of(const std::string& id) { return id.size() > 1 && id[0] == 'M' ? id.substr(1) : ""; }

// First frame (row) of `n_rows` rows of `width` values with a NaN/Inf, or -1.
int64_t first_non_finite(const double* v, int64_t n_rows, int64_t width) {
  for (int64_t r = 0; r < n_rows; ++r)
    for (int64_t k = 0; k < width; ++k)
      if (!std::isfinite(v[r * width + k])) return r;
  return -1;
}

void check_joint_shape(const NpyArray& a, const Skeleton& sk, const std::string& path) {
  const bool hml = sk.name == "humanml3d";
  const std::string want = hml ? "(T, 22, 3), (T, 24, 3) or (T, 52, 3)" : "(T, 21, 3)";
  if (a.shape.size() != 3 || a.shape[2] != 3)
    throw bad_input("shape has rank " + std::to_string(a.shape.size()) + ", expected " + want)
        .file(path).field("shape");
  const int64_t j = a.shape[1];
  bool ok = hml ? (j == 22 || j == 24 || j == 52) : j == sk.joints;
  if (!ok)
    throw bad_input("has " + std::to_string(j) + " joints per frame, expected " + want +
                    (hml ? " (the first 22 are used)" : ""))
        .file(path).field("shape");
}

// (T, J, 3) joints -> the skeleton's first J joints, mirrored when asked.
void load_joints(const Layout& L, const std::string& id, const std::string& file_id, bool mirror,
                 Loaded& out) {
  const std::string path = L.motion_dir + "/" + file_id + ".npy";
  NpyArray a = read_npy_real(path, "joint positions (metres)");
  check_joint_shape(a, *L.sk, path);
  const int64_t frames = a.shape[0], j_in = a.shape[1], J = L.sk->joints;
  if (const char* why = length_skip_reason(frames - 1, L.opts->min_len, L.opts->max_len, *L.sk)) {
    out.skip_reason = why;
    out.skip_example = id + " (" + std::to_string(frames - 1) + " rows)";
    return;
  }
  RawClip& c = out.raw;
  c.id = id;
  c.frames = frames;
  c.joints = J;
  c.source_file = path;
  c.positions.resize(size_t(frames * J * 3));
  for (int64_t t = 0; t < frames; ++t)
    std::copy_n(a.data.data() + t * j_in * 3, J * 3, c.positions.data() + t * J * 3);
  if (int64_t bad = first_non_finite(c.positions.data(), frames, J * 3); bad >= 0) {
    out.skip_reason = "NaN/Inf joint positions";
    out.skip_example = path + " (frame " + std::to_string(bad) + ")";
    return;
  }
  if (mirror) mirror_joints(c.positions.data(), frames, J);
}

void load_features(const Layout& L, const std::string& id, Loaded& out) {
  const std::string path = L.motion_dir + "/" + id + ".npy";
  std::vector<int64_t> shape;
  std::vector<float> f = read_npy_f32(path, &shape);
  const int D = L.sk->feature_dim;
  if (shape.size() != 2 || shape[1] != D)
    throw bad_input("shape is not (R, " + std::to_string(D) + ") (" + L.sk->name + " features)")
        .file(path).field("shape");
  if (const char* why = length_skip_reason(shape[0], L.opts->min_len, L.opts->max_len, *L.sk)) {
    out.skip_reason = why;
    out.skip_example = id + " (" + std::to_string(shape[0]) + " rows)";
    return;
  }
  for (int64_t r = 0; r < shape[0]; ++r)
    for (int d = 0; d < D; ++d)
      if (!std::isfinite(f[size_t(r * D + d)])) {
        out.skip_reason = "NaN/Inf feature values (as 007975 in HumanML3D)";
        out.skip_example = path + " (row " + std::to_string(r) + ")";
        return;
      }
  out.feat = FeatureClip{id, shape[0], D, std::move(f), {}, path};
}

// Captions of `id`: its own (texts/<id>.txt or the annotation entry), else, for a mirror
// copy made here, the base clip's captions mirrored.
std::vector<Caption> load_captions(const Layout& L, const std::string& id, bool mirrored_here) {
  const std::string own = mirrored_here ? "" : id;
  auto read_for = [&](const std::string& key, bool* found) -> std::vector<Caption> {
    if (!L.opts->annotations.empty()) {
      auto it = L.annotations.find(key);
      *found = it != L.annotations.end();
      return *found ? it->second.captions : std::vector<Caption>{};
    }
    const std::string path = L.texts_dir + "/" + key + ".txt";
    *found = probe_file(path).state != FilePresence::Missing;
    return *found ? read_caption_file(path) : std::vector<Caption>{};  // unreadable: fatal
  };
  bool found = false;
  std::vector<Caption> caps = read_for(id, &found);
  if (found || !L.opts->mirror || base_of(id).empty()) return caps;
  caps = read_for(base_of(id), &found);
  return mirror_captions(caps);
}

void load_one(const Layout& L, const std::string& id, Loaded& out) {
  const bool joints = L.opts->input == "joints";
  bool mirror_here = false;
  std::string file_id = id;
  if (!L.on_disk.count(id)) {
    if (joints && L.opts->mirror && L.on_disk.count(base_of(id))) {
      mirror_here = true;
      file_id = base_of(id);
    } else {
      out.skip_reason = "listed in a split but no motion file";
      out.skip_example = L.motion_dir + "/" + id + ".npy";
      return;
    }
  }
  if (joints) load_joints(L, id, file_id, mirror_here, out);
  else load_features(L, id, out);
  if (!out.skip_reason.empty()) return;
  std::vector<Caption> caps = load_captions(L, id, mirror_here);
  if (caps.empty()) {
    out.skip_reason = "no captions";
    out.skip_example = L.opts->annotations.empty() ? L.texts_dir + "/" + id + ".txt" : id;
    return;
  }
  (joints ? out.raw.captions : out.feat.captions) = std::move(caps);
}

Layout open_layout(const PrepareOptions& opts, const Skeleton& sk) {
  Layout L{&opts, &sk, opts.root + (opts.input == "joints" ? "/joints" : "/new_joint_vecs"),
           opts.root + "/texts", {}, {}};
  std::vector<std::string> ids;
  try {
    ids = list_ids_with_extension(L.motion_dir, ".npy");
  } catch (Error& e) {
    throw e.hint("data.input: " + opts.input + " reads " + L.motion_dir + "/<id>.npy");
  }
  if (ids.empty())
    throw bad_input("empty folder: no .npy files").file(L.motion_dir)
        .hint("data.input: " + opts.input + " reads " + L.motion_dir + "/<id>.npy");
  L.on_disk.insert(ids.begin(), ids.end());
  if (!opts.annotations.empty()) L.annotations = read_kit_annotations(opts.annotations);
  else if (!std::filesystem::is_directory(L.texts_dir))
    throw bad_input("no texts/ folder of caption files").file(L.texts_dir)
        .hint("set data.annotations to a TMR annotations JSON instead");
  return L;
}

}  // namespace

PreparedSource load_layout_source(const PrepareOptions& opts) {
  PreparedSource src;
  src.dataset = opts.source;
  src.skeleton = &skeleton_by_name(opts.source);
  if (opts.input == "joints") src.offsets = resolve_target_offsets(opts, *src.skeleton);
  src.splits = read_split_lists(opts.root);
  if (opts.mirror)
    for (auto& [name, ids] : src.splits) {
      std::set<std::string> listed(ids.begin(), ids.end());
      for (size_t i = 0, n = ids.size(); i < n; ++i)
        if (ids[i][0] != 'M' && !listed.count(mirrored_id(ids[i]))) ids.push_back(mirrored_id(ids[i]));
    }
  Layout L = open_layout(opts, *src.skeleton);
  std::set<std::string> wanted_set;
  for (const auto& [name, ids] : src.splits) wanted_set.insert(ids.begin(), ids.end());
  std::vector<std::string> wanted(wanted_set.begin(), wanted_set.end());
  std::vector<Loaded> loaded(wanted.size());
  parallel_for(int64_t(wanted.size()), opts.threads,
               [&](int64_t i) { load_one(L, wanted[size_t(i)], loaded[size_t(i)]); });
  for (size_t i = 0; i < loaded.size(); ++i) {
    Loaded& l = loaded[i];
    if (!l.skip_reason.empty()) {
      src.skipped.add(l.skip_reason, l.skip_example);
      src.skipped_ids.insert(wanted[i]);
    }
    else if (opts.input == "joints") src.raw.push_back(std::move(l.raw));
    else src.given.push_back(std::move(l.feat));
  }
  return src;
}

}  // namespace mg
