// `prepare`: source -> plan (length filter, captions) -> features -> statistics ->
// motions.h5, written atomically.
#include "dataprep/prepare/prepare.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_hash.h"
#include "dataprep/bvh/bvh_reader.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/layout/split_lists.h"
#include "dataprep/prepare/clip_plan.h"
#include "dataprep/prepare/extraction.h"
#include "dataprep/prepare/prepare_source.h"
#include "dataprep/prepare/prepare_stats.h"

namespace mg {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

PreparedSource load_source(const PrepareOptions& opts) {
  if (opts.source == "humanml3d" || opts.source == "kit") return load_layout_source(opts);
  if (opts.source == "bvh") return load_bvh_source(opts);
  if (opts.source == "amass") return load_amass_source(opts);
  if (opts.source == "synthetic") return load_synthetic_source(opts);
  throw bad_input("unknown source '" + opts.source + "'").field("data.source");
}

ClipPlan make_plan(const PrepareOptions& opts, const PreparedSource& src, SkipLog& clip_skips,
                   SkipLog& caption_skips) {
  std::vector<std::string> ids;
  std::vector<int64_t> rows;
  std::vector<const std::vector<Caption>*> caps;
  for (const RawClip& c : src.raw) {
    ids.push_back(c.id);
    rows.push_back(c.frames - 1);  // extraction gives T - 1 rows
    caps.push_back(&c.captions);
  }
  for (const FeatureClip& f : src.given) {
    ids.push_back(f.id);
    rows.push_back(f.rows);
    caps.push_back(&f.captions);
  }
  return plan_clips(ids, rows, caps, opts.min_len, opts.max_len, *src.skeleton, clip_skips, caption_skips);
}

// ids, offsets, captions and splits of the kept clips.
void assemble(const PreparedSource& src, ClipPlan& plan, MotionsFile& m, SkipLog& clip_skips) {
  std::map<std::string, int32_t> index;
  for (size_t k = 0; k < plan.clips.size(); ++k) {
    PlannedClip& c = plan.clips[k];
    index[c.id] = int32_t(k);
    m.ids.push_back(c.id);
    for (Caption& cap : c.captions) {
      m.caption_text.push_back(std::move(cap.text));
      m.caption_tokens.push_back(std::move(cap.tokens));
      m.caption_motion.push_back(int32_t(k));
      m.caption_start.push_back(cap.start);
      m.caption_end.push_back(cap.end);
    }
  }
  m.offsets = plan.offsets;
  std::set<std::string> known(src.skipped_ids);
  for (const RawClip& c : src.raw) known.insert(c.id);
  for (const FeatureClip& f : src.given) known.insert(f.id);
  for (const std::string& name : split_names()) m.splits[name] = {};
  for (const auto& [name, ids] : src.splits)
    for (const std::string& id : ids) {
      auto it = index.find(id);
      if (it != index.end()) m.splits[name].push_back(it->second);
      else if (!known.count(id)) clip_skips.add("listed in a split but no clip", id);
    }
}

PrepareReport finish_report(const SkipLog& clip_skips, const SkipLog& caption_skips,
                            const MotionsFile& m, const ClipPlan& plan) {
  PrepareReport r;
  r.clips = m.clips();
  r.frames = m.offsets.back();
  r.skipped = clip_skips.total();
  r.warnings = clip_skips.lines();
  for (const std::string& l : caption_skips.lines()) r.warnings.push_back("caption: " + l);
  r.dropped_captions = plan.dropped_captions;
  clip_skips.log("clips skipped");
  caption_skips.log("captions dropped");
  return r;
}

}  // namespace

void check_prepare_options(const PrepareOptions& o) {
  if ((o.source == "humanml3d" || o.source == "kit") && o.root.empty())
    throw bad_input("data.source: " + o.source + " needs the dataset folder").field("data.root");
  if ((o.source == "humanml3d" || o.source == "kit") && !std::filesystem::is_directory(o.root))
    throw bad_input("no such folder: " + o.root).field("data.root");
  if (o.source == "bvh" && o.bvh.dir.empty())
    throw bad_input("data.source: bvh needs the folder of .bvh files").field("data.bvh.dir");
  if (o.source == "amass") {
    if (o.amass.dir.empty())
      throw bad_input("data.source: amass needs the AMASS folder").field("data.amass.dir");
    if (!std::filesystem::is_directory(o.amass.dir))
      throw bad_input("no such folder: " + o.amass.dir).field("data.amass.dir");
    if (!o.amass.index.empty() && o.root.empty())
      throw bad_input("data.amass.index needs the HumanML3D folder for texts/ and the split lists")
          .field("data.root");
    if (!o.amass.index.empty() && o.amass.resample != "stride")
      throw bad_input("index.csv's frame numbers count every int(fps/20)-th frame: resampling would "
                      "crop other frames").field("data.amass.resample").hint("use stride with data.amass.index");
    if (!o.amass.index.empty() && !o.amass.captions.empty())
      throw bad_input("with data.amass.index the captions are HumanML3D's texts/ in data.root")
          .field("data.amass.captions");
  }
  if (o.mirror && o.input == "features")
    throw bad_input("mirroring needs joints: there is no exact feature-space mirror")
        .field("data.mirror").hint("use data.input: joints, or ship the M files in new_joint_vecs/");
  if (o.input == "features" && o.source != "humanml3d" && o.source != "kit")
    throw bad_input("input: features needs a humanml3d or kit folder").field("data.input");
  if (o.mean_file.empty() != o.std_file.empty())
    throw bad_input("set both data.mean_file and data.std_file, or neither")
        .field(o.mean_file.empty() ? "data.mean_file" : "data.std_file");
  int lo = o.min_len > 0 ? o.min_len : (o.source == "kit" ? 24 : 40);
  if (o.max_len <= lo)
    throw bad_input("data.max_len " + std::to_string(o.max_len) + " must exceed min_len " +
                    std::to_string(lo)).field("data.max_len");
}

PrepareReport run_prepare(const PrepareOptions& opts, const std::string& output_path) {
  return run_prepare(opts, output_path, "");
}

PrepareReport run_prepare(const PrepareOptions& opts, const std::string& output_path,
                          const std::string& config_yaml) {
  check_prepare_options(opts);
  auto t0 = std::chrono::steady_clock::now();
  PreparedSource src = load_source(opts);
  SkipLog clip_skips = src.skipped, caption_skips;
  ClipPlan plan = make_plan(opts, src, clip_skips, caption_skips);
  const double read_s = seconds_since(t0);
  if (plan.clips.empty()) {
    std::string why;
    for (const std::string& l : clip_skips.lines()) why += (why.empty() ? "" : "; ") + l;
    throw bad_input("no clip left to write" + (why.empty() ? std::string() : ": " + why))
        .field("data.source");
  }
  MotionsFile m;
  m.dataset = src.dataset;
  m.fps = src.skeleton->fps;
  m.joints = src.skeleton->joints;
  m.feature_dim = src.skeleton->feature_dim;
  m.features.resize(size_t(plan.offsets.back() * m.feature_dim));
  auto t1 = std::chrono::steady_clock::now();
  const int64_t extracted = fill_features(src, plan, opts.threads, m.features.data());
  const double extract_s = seconds_since(t1);
  assemble(src, plan, m, clip_skips);
  fill_statistics(opts, m);
  m.inputs_sha256 = hash_input_paths(prepare_inputs(opts));
  m.config_yaml = config_yaml;
  auto t2 = std::chrono::steady_clock::now();
  const std::string parent = std::filesystem::path(output_path).parent_path().string();
  if (!parent.empty()) make_dirs(parent);
  write_motions(output_path, m);
  PrepareReport r = finish_report(clip_skips, caption_skips, m, plan);
  r.extracted_frames = extracted;
  r.read_seconds = read_s;
  r.extract_seconds = extract_s;
  r.write_seconds = seconds_since(t2);
  return r;
}

std::vector<std::string> prepare_inputs(const PrepareOptions& opts) {
  std::vector<std::string> in;
  if (opts.source == "humanml3d" || opts.source == "kit") {
    for (const std::string& name : split_names()) in.push_back(opts.root + "/" + name + ".txt");
    in.push_back(opts.root + (opts.input == "joints" ? "/joints" : "/new_joint_vecs"));
    in.push_back(opts.annotations.empty() ? opts.root + "/texts" : opts.annotations);
  } else if (opts.source == "amass") {
    const AmassOptions& a = opts.amass;
    for (const std::string* p : {&a.dir, &a.index, &a.humanact12, &a.male_model, &a.female_model,
                                 &a.neutral_model, &a.captions})
      if (!p->empty()) in.push_back(*p);
    if (!a.index.empty()) {
      for (const std::string& name : split_names()) in.push_back(opts.root + "/" + name + ".txt");
      in.push_back(opts.root + "/texts");
    }
  } else if (opts.source == "bvh" && !opts.bvh.dir.empty()) {
    std::error_code ec;
    if (std::filesystem::is_directory(opts.bvh.dir, ec)) in = bvh_input_files(opts.bvh);
    for (const std::string& name : split_names())
      if (std::filesystem::exists(opts.bvh.dir + "/" + name + ".txt", ec))
        in.push_back(opts.bvh.dir + "/" + name + ".txt");
  }
  for (const std::string* f : {&opts.target_file, &opts.mean_file, &opts.std_file})
    if (!f->empty()) in.push_back(*f);
  return in;
}

}  // namespace mg
