// data.source: amass — AMASS SMPL+H G sequences to RawClips of the 22 HumanML3D joints
// (docs/motion-representation.md#from-amass-to-joints):
//   with data.amass.index: HumanML3D as upstream makes it — each index row's source (an
//     AMASS .npz under data.amass.dir, or a HumanAct12 joint .npy under
//     data.amass.humanact12) to joints once, then cropped per row, x negated, and its M
//     twin mirrored; captions texts/<id>.txt and the split lists from data.root. Only rows
//     whose id or M id a split lists are made. A missing source file is a counted skip.
//   without: every *.npz under data.amass.dir is one clip (id = its path below the folder
//     without ".npz", '/' -> '_'), all frames (strided, or interpolated to 20 fps with
//     data.amass.resample: interpolate), x negated; captions from
//     data.amass.captions, splits from the lists beside the files or all train.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>

#include "core/error.h"
#include "core/parallel_for.h"
#include "core/progress.h"
#include "dataprep/amass/amass_sequence.h"
#include "dataprep/amass/humanml3d_index.h"
#include "dataprep/layout/caption_file.h"
#include "dataprep/layout/caption_side_file.h"
#include "dataprep/layout/file_probe.h"
#include "dataprep/layout/split_lists.h"
#include "dataprep/motion/mirror.h"
#include "dataprep/motion/resample.h"
#include "dataprep/npy/npy.h"
#include "dataprep/prepare/caption_mirror.h"
#include "dataprep/prepare/prepare_source.h"

namespace fs = std::filesystem;

namespace mg {
namespace {

constexpr int kBodyJoints = 22;  // the joints HumanML3D's features use (of 52, or 24)

// The body models, each read on first use (a run of male sequences never reads the female
// file) and shared by the threads.
class BodyModels {
 public:
  explicit BodyModels(const AmassOptions& o) : o_(o) {}

  const BodyModel& for_sequence(const AmassSequence& s) {
    std::string field = "data.amass." + s.gender + "_model";
    const std::string* path = s.gender == "male" ? &o_.male_model
                            : s.gender == "female" ? &o_.female_model : &o_.neutral_model;
    if (s.gender == "neutral" && path->empty()) {  // upstream: every non-male sequence is female
      path = &o_.female_model;
      field = "data.amass.female_model";
    }
    if (path->empty())
      throw bad_input(s.path + " is a " + s.gender + " sequence and no such body model is set").field(field)
          .hint("the SMPL-H model.npz files come from the MANO/SMPL-H site; they are never bundled");
    std::lock_guard<std::mutex> lock(mu_);
    auto& slot = models_[*path];
    if (!slot) slot = std::make_unique<BodyModel>(load_body_model(*path));
    return *slot;
  }

 private:
  const AmassOptions& o_;
  std::mutex mu_;
  std::map<std::string, std::unique_ptr<BodyModel>> models_;
};

// The first 22 joints of (frames, joints, 3) positions.
std::vector<double> body_joints(const std::vector<double>& all, int64_t frames, int64_t joints) {
  std::vector<double> out(size_t(frames * kBodyJoints * 3));
  for (int64_t t = 0; t < frames; ++t)
    std::copy_n(&all[size_t(t * joints * 3)], kBodyJoints * 3, &out[size_t(t * kBodyJoints * 3)]);
  return out;
}

void negate_x(std::vector<double>& p) {
  for (size_t i = 0; i < p.size(); i += 3) p[i] = -p[i];
}

// Joints of one AMASS sequence at 20 fps (data.amass.resample), 22 body joints, upstream
// pose_data axes.
std::vector<double> sequence_body_joints(const std::string& path, const AmassOptions& o, BodyModels& models,
                                         int64_t* frames, int64_t* odd_rate) {
  thread_local AmassSequence s;  // one set of buffers a thread (amass_sequence.h)
  read_amass_sequence(path, s);
  const BodyModel& m = models.for_sequence(s);
  if (o.resample == "interpolate") {
    int64_t all = 0;
    const std::vector<double> p = amass_joints(s, m, kBodyJoints, 1, &all, 1);
    return resample_positions(p, all, kBodyJoints, snapped_frame_rate(s.fps), 20.0, frames);
  }
  if (std::fmod(s.fps, 20.0) != 0) ++*odd_rate;
  return amass_joints(s, m, kBodyJoints, 1, frames);
}

// A HumanAct12 joint file (T, >= 22, 3), taken as it is.
std::vector<double> humanact12_body_joints(const std::string& path, int64_t* frames) {
  NpyArray a = read_npy_real(path, "HumanAct12 joint positions (metres)");
  if (a.shape.size() != 3 || a.shape[1] < kBodyJoints || a.shape[2] != 3)
    throw bad_input("shape is not (T, J >= 22, 3)").file(path).field("shape");
  for (size_t i = 0; i < a.data.size(); ++i)
    if (!std::isfinite(a.data[i]))
      throw bad_input("NaN/Inf at frame " + std::to_string(int64_t(i) / (a.shape[1] * 3))).file(path).field("data");
  *frames = a.shape[0];
  return body_joints(a.data, a.shape[0], a.shape[1]);
}

RawClip make_clip(const std::string& id, std::vector<double> positions, const std::string& source) {
  RawClip c;
  c.id = id;
  c.joints = kBodyJoints;
  c.frames = int64_t(positions.size()) / (kBodyJoints * 3);
  c.positions = std::move(positions);
  c.source_file = source;
  return c;
}

void log_odd_rates(int64_t n) {
  if (n > 0)
    spdlog::warn("prepare: {} AMASS sequence(s) have a capture rate that is not a multiple of 20 fps; "
                 "taken every int(fps/20)-th frame as HumanML3D does, they play faster than recorded "
                 "(data.amass.resample: interpolate keeps their speed)", n);
}

// ---- index.csv mode ----

struct SourceRows {
  std::string rel;                     // below pose_data/
  std::vector<const IndexRow*> rows;
};

bool from_humanact12(const SourceRows& s) { return is_humanact12_row(*s.rows.front()); }

std::string source_file_of(const SourceRows& s, const AmassOptions& o) {
  if (from_humanact12(s))
    return o.humanact12 + "/" + fs::path(s.rel).filename().string();
  return o.dir + "/" + s.rel.substr(0, s.rel.size() - fs::path(s.rel).extension().string().size()) + ".npz";
}

// Captions of `id` from texts/, the base's mirrored for an M id without its own file.
std::vector<Caption> index_captions(const std::string& texts, const std::string& id) {
  const std::string own = texts + "/" + id + ".txt";
  if (probe_file(own).state != FilePresence::Missing) return read_caption_file(own);
  if (id.size() > 1 && id[0] == 'M') {
    const std::string base = texts + "/" + id.substr(1) + ".txt";
    if (probe_file(base).state != FilePresence::Missing) return mirror_captions(read_caption_file(base));
  }
  return {};
}

PreparedSource load_by_index(const PrepareOptions& opts, PreparedSource src) {
  const AmassOptions& o = opts.amass;
  src.splits = read_split_lists(opts.root);
  std::set<std::string> wanted;
  for (const auto& [name, ids] : src.splits) wanted.insert(ids.begin(), ids.end());
  const std::vector<IndexRow> rows = read_humanml3d_index(o.index);
  std::map<std::string, size_t> slot;
  std::vector<SourceRows> sources;
  bool any_humanact12 = false;
  for (const IndexRow& r : rows) {
    if (!wanted.count(r.id) && !wanted.count(mirrored_id(r.id))) continue;
    const std::string rel = index_relative_source(r, o.index);
    auto [it, fresh] = slot.emplace(rel, sources.size());
    if (fresh) sources.push_back({rel, {}});
    sources[it->second].rows.push_back(&r);
    any_humanact12 |= is_humanact12_row(r);
  }
  if (any_humanact12 && o.humanact12.empty())
    throw bad_input("index.csv lists HumanAct12 clips and no folder is set for them").field("data.amass.humanact12")
        .file(o.index).hint("set it to the folder of HumanAct12 joint .npy files (P01G01R01F0069T0143A0102.npy, ...)");
  BodyModels models(o);
  struct Made {
    std::vector<RawClip> clips;
    std::string missing;  // the source file, when absent
  };
  std::vector<Made> made(sources.size());
  std::atomic<int64_t> odd_rate{0};
  Progress progress("prepare: amass", int64_t(sources.size()), "sources");
  std::mutex progress_mu;
  parallel_for(int64_t(sources.size()), opts.threads, [&](int64_t i) {
    const SourceRows& s = sources[size_t(i)];
    const std::string file = source_file_of(s, o);
    Made& out = made[size_t(i)];
    if (probe_file(file).state == FilePresence::Missing) {
      out.missing = file;
    } else {
      int64_t frames = 0, odd = 0;
      std::vector<double> joints = from_humanact12(s) ? humanact12_body_joints(file, &frames)
                                       : sequence_body_joints(file, o, models, &frames, &odd);
      odd_rate += odd;
      for (const IndexRow* r : s.rows) {
        const FrameRange k = index_frames(*r, frames);
        std::vector<double> p(joints.begin() + k.begin * kBodyJoints * 3, joints.begin() + k.end * kBodyJoints * 3);
        if (!is_humanact12_row(*r)) negate_x(p);
        if (wanted.count(mirrored_id(r->id)))
          out.clips.push_back(make_clip(mirrored_id(r->id), mirrored_joints(p, k.length(), kBodyJoints), file));
        if (wanted.count(r->id)) out.clips.push_back(make_clip(r->id, std::move(p), file));
      }
    }
    std::lock_guard<std::mutex> lock(progress_mu);
    progress.advance();
  });
  progress.finish();
  log_odd_rates(odd_rate);
  const std::string texts = opts.root + "/texts";
  for (size_t i = 0; i < sources.size(); ++i) {
    if (!made[i].missing.empty()) {
      for (const IndexRow* r : sources[i].rows)
        for (const std::string& id : {r->id, mirrored_id(r->id)})
          if (wanted.count(id)) {
            src.skipped.add("source file missing", made[i].missing);
            src.skipped_ids.insert(id);
          }
      continue;
    }
    for (RawClip& c : made[i].clips) {
      c.captions = index_captions(texts, c.id);
      if (c.captions.empty()) {
        src.skipped.add("no captions", texts + "/" + c.id + ".txt");
        src.skipped_ids.insert(c.id);
      } else {
        src.raw.push_back(std::move(c));
      }
    }
  }
  if (opts.mirror) add_mirror_copies(src);
  return src;
}

// ---- folder mode ----

std::vector<std::string> npz_files_below(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, fs::directory_options::follow_directory_symlink, ec), end;
       !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".npz") files.push_back(it->path().string());
  if (ec) throw bad_input("cannot list the folder: " + ec.message()).file(dir).field("data.amass.dir");
  std::sort(files.begin(), files.end());
  if (files.empty()) throw bad_input("no .npz files below the folder").file(dir).field("data.amass.dir");
  return files;
}

std::string clip_id_of(const std::string& file, const std::string& dir) {
  std::string id = fs::path(file).lexically_relative(dir).replace_extension().generic_string();
  std::replace(id.begin(), id.end(), '/', '_');
  return id;
}

PreparedSource load_folder(const PrepareOptions& opts, PreparedSource src) {
  const AmassOptions& o = opts.amass;
  const std::vector<std::string> files = npz_files_below(o.dir);
  std::map<std::string, std::vector<Caption>> captions;
  if (!o.captions.empty()) captions = read_caption_side_file(o.captions);
  // Ids and captions are checked before any sequence is read: a typo fails at once.
  std::vector<std::string> ids;
  std::set<std::string> unique;
  for (const std::string& f : files) {
    ids.push_back(clip_id_of(f, o.dir));
    if (!unique.insert(ids.back()).second)
      throw bad_input("two files give the clip id '" + ids.back() + "'").file(f).field("data.amass.dir")
          .hint("ids are the paths below data.amass.dir with '/' as '_'");
  }
  for (const auto& [id, caps] : captions)
    if (!unique.count(id))
      throw bad_input("caption id '" + id + "' has no .npz below " + o.dir).file(o.captions)
          .field("data.amass.captions").hint("caption lines are '<clip id>#<caption>'");
  BodyModels models(o);
  std::vector<RawClip> clips(files.size());
  std::atomic<int64_t> odd_rate{0};
  Progress progress("prepare: amass", int64_t(files.size()), "sequences");
  std::mutex progress_mu;
  parallel_for(int64_t(files.size()), opts.threads, [&](int64_t i) {
    int64_t frames = 0, odd = 0;
    std::vector<double> p = sequence_body_joints(files[size_t(i)], o, models, &frames, &odd);
    odd_rate += odd;
    negate_x(p);
    clips[size_t(i)] = make_clip(ids[size_t(i)], std::move(p), files[size_t(i)]);
    auto it = captions.find(ids[size_t(i)]);
    if (it != captions.end()) clips[size_t(i)].captions = it->second;
    std::lock_guard<std::mutex> lock(progress_mu);
    progress.advance();
  });
  progress.finish();
  log_odd_rates(odd_rate);
  src.raw = std::move(clips);
  if (fs::exists(o.dir + "/train.txt")) {
    src.splits = read_split_lists(o.dir);
  } else {
    for (const std::string& name : split_names()) src.splits[name] = {};
    for (const RawClip& c : src.raw) src.splits["train"].push_back(c.id);
  }
  if (opts.mirror) add_mirror_copies(src);
  return src;
}

}  // namespace

PreparedSource load_amass_source(const PrepareOptions& opts) {
  PreparedSource src;
  src.dataset = "amass";
  src.skeleton = &humanml3d_skeleton();
  src.offsets = resolve_target_offsets(opts, *src.skeleton);
  return opts.amass.index.empty() ? load_folder(opts, std::move(src)) : load_by_index(opts, std::move(src));
}

}  // namespace mg
