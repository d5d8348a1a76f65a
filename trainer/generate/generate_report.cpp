#include "trainer/generate/generate_report.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/build_info.h"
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
  ReportSample s;
  s.name = j.at("name").as_string(path + ": name");
  s.task = j.at("task").as_string(path + ": task");
  s.caption = j.at("text").as_string(path + ": text");
  s.parsed = j.at("parsed").as_bool(path + ": parsed");
  s.error = j.at("error").as_string(path + ": error");
  s.codes = ints(j.at("codes"), path + ": codes");
  s.condition = ints(j.at("condition"), path + ": condition");
  const std::vector<int64_t> frames = ints(j.at("condition_frames"), path + ": condition_frames");
  // The condition codes where the answer holds them: its first / last windows or the key
  // windows, which are the windows of the condition frames.
  s.condition_code.assign(s.codes.size(), false);
  if (!s.codes.empty()) {
    const int64_t d = std::max<int64_t>(1, j.at("frames").as_int(path + ": frames") / int64_t(s.codes.size()));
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
    f.label = "generated";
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
