#include "trainer/generate/generate_report.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/error.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/motion/recovery.h"
#include "dataprep/npy/npy.h"

namespace mg {
namespace {

std::vector<int64_t> ints(const Json& a, const std::string& what) {
  std::vector<int64_t> v;
  for (const Json& x : a.as_array(what)) v.push_back(x.as_int(what));
  return v;
}

ReportSample sample_of(const std::string& dir, const Skeleton& sk) {
  const std::string path = dir + "/sample.json";
  const Json j = Json::parse(read_file(path), path);
  // Every field named with its file: a missing key or another type is the file's fault.
  auto field = [&](const char* key) -> const Json& {
    if (!j.contains(key)) throw bad_input("missing key").file(path).field(key);
    return j.at(key);
  };
  ReportSample s;
  s.name = field("name").as_string(path + ": name");
  s.task = field("task").as_string(path + ": task");
  s.caption = field("text").as_string(path + ": text");
  const bool captioned = s.task == task_name(TaskKind::M2T);
  if (captioned) s.caption = "generated caption: " + field("caption").as_string(path + ": caption");
  s.parsed = field("parsed").as_bool(path + ": parsed");
  s.error = field("error").as_string(path + ": error");
  s.codes = ints(field("codes"), path + ": codes");
  s.condition = ints(field("condition"), path + ": condition");
  const std::vector<int64_t> frames = ints(field("condition_frames"), path + ": condition_frames");
  // The condition codes where the answer holds them: its first / last windows or the key
  // windows, which are the windows of the condition frames.
  s.condition_code.assign(s.codes.size(), false);
  if (!s.codes.empty()) {
    const int64_t d = std::max<int64_t>(1, field("frames").as_int(path + ": frames") / int64_t(s.codes.size()));
    for (int64_t f : frames)
      if (f / d < int64_t(s.codes.size())) s.condition_code[size_t(f / d)] = true;
    const NpyArray joints = read_npy_real(dir + "/joints.npy", "joints");
    const NpyArray features = read_npy_real(dir + "/features.npy", "features");
    if (joints.shape.size() != 3 || joints.shape[1] != sk.joints || joints.shape[2] != 3)
      throw bad_input("expected (frames, " + std::to_string(sk.joints) + ", 3)").file(dir + "/joints.npy");
    if (features.shape.size() != 2 || features.shape[0] != joints.shape[0] || features.shape[1] != sk.feature_dim)
      throw bad_input("expected (" + std::to_string(joints.shape[0]) + ", " + std::to_string(sk.feature_dim) + ")")
          .file(dir + "/features.npy");
    ReportFigure f;
    f.label = captioned ? "the motion captioned" : "generated";
    f.frames = joints.shape[0];
    f.joints.assign(joints.data.begin(), joints.data.end());
    const std::vector<float> feats(features.data.begin(), features.data.end());
    f.contacts = contact_bits(feats.data(), f.frames, sk.feature_dim);
    f.condition_frames = frames;
    s.figures.push_back(std::move(f));
  }
  return s;
}

}  // namespace

std::map<std::string, ReportFigure> split_ground_truths(const std::string& motions_path,
                                                        const std::vector<PromptSpec>& prompts,
                                                        const std::vector<PromptSource>& sources) {
  std::map<std::string, ReportFigure> truths;
  if (sources.empty()) return truths;
  const MotionsFile index = read_motions_index(motions_path);
  const MotionRowsReader reader(motions_path, index);
  for (size_t i = 0; i < prompts.size() && i < sources.size(); ++i) {
    const PromptSource& s = sources[i];
    const std::vector<float> raw = reader.rows(s.clip, s.start, s.rows);
    ReportFigure f;
    f.label = "ground truth";
    f.frames = s.rows;
    f.joints = recover_from_ric(raw.data(), s.rows, index.feature_dim);
    f.contacts = contact_bits(raw.data(), s.rows, index.feature_dim);
    f.condition_frames = s.condition_frames;
    truths[prompts[i].name] = std::move(f);
  }
  return truths;
}

void write_generate_report(const std::string& path, const std::vector<Json>& entries, const Skeleton& sk,
                           double fps, const std::vector<ChartGroup>& curves,
                           const std::map<std::string, ReportFigure>& truths) {
  HtmlReport r;
  r.title = "MotionGPT samples";
  r.subtitle = "Made by " + build_version() + ".";
  r.notes = {"Each sample plays the motion decoded from the model's answer, beside the ground truth its prompt was "
             "made from where there is one; orange marks the frames that show the pose condition, green dots the "
             "foot contacts. The files of each sample are in its folder beside this page."};
  r.skeleton = &sk;
  r.fps = fps;
  r.curves = curves;
  for (const Json& e : entries) {
    ReportSample s = sample_of(e.at("dir").as_string("index entry: dir"), sk);
    if (auto t = truths.find(s.name); t != truths.end()) s.figures.insert(s.figures.begin(), t->second);
    r.samples.push_back(std::move(s));
  }
  write_html_report(path, r);
}

}  // namespace mg
