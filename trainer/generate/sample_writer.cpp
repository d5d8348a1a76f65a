#include "trainer/generate/sample_writer.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/error.h"
#include "core/json.h"
#include "dataprep/bvh/bvh_writer.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/npy/npy.h"
#include "dataprep/render/motion_render.h"

namespace mg {

std::vector<int64_t> condition_frames(const SampleResult& r, const ConditionSplit& split, int d) {
  return condition_frames(r.prompt.task, r.codes, r.prompt.condition, split, d);
}

std::vector<int64_t> key_windows(const std::vector<int64_t>& codes, const std::vector<int64_t>& keys) {
  std::vector<int64_t> out;
  for (size_t w = 0, k = 0; w < codes.size() && k < keys.size(); ++w)
    if (codes[w] == keys[k]) out.push_back(int64_t(w)), ++k;
  return out;
}

std::vector<int64_t> condition_windows(TaskKind task, const std::vector<int64_t>& codes,
                                       const std::vector<int64_t>& condition, const ConditionSplit& split) {
  std::vector<int64_t> out;
  const int64_t windows = int64_t(codes.size());
  const int64_t n = int64_t(condition.size());
  switch (condition_shape(task)) {
    case TaskKind::T2M:
    case TaskKind::M2T: break;
    case TaskKind::Init:
      for (int64_t w = 0; w < std::min(n, windows); ++w) out.push_back(w);
      break;
    case TaskKind::Last:
      for (int64_t w = std::max<int64_t>(0, windows - n); w < windows; ++w) out.push_back(w);
      break;
    case TaskKind::Inbetween: {
      // The condition lists the first codes, then the last (reproduces_condition's split).
      const int64_t first = std::min<int64_t>(n, split.init_codes);
      const int64_t last = std::min<int64_t>(n - first, split.last_codes);
      for (int64_t w = 0; w < std::min(first, windows); ++w) out.push_back(w);
      for (int64_t w = std::max(windows - last, std::min(first, windows)); w < windows; ++w) out.push_back(w);
      break;
    }
    case TaskKind::Key:
      out = key_windows(codes, condition);
      break;
    default:
      throw internal_error(std::string("condition_windows: no shape for task ") + task_name(task));
  }
  return out;
}

std::vector<int64_t> condition_frames(TaskKind task, const std::vector<int64_t>& codes,
                                      const std::vector<int64_t>& condition, const ConditionSplit& split, int d) {
  return frames_of_windows(condition_windows(task, codes, condition, split), d);
}

std::string write_sample(const GenerateJob& job, const SampleResult& r) {
  const std::string dir = job.output_dir + "/" + r.prompt.name;
  make_dirs(dir);
  const Skeleton& sk = skeleton_by_name(job.skeleton);
  const int64_t frames = r.joints.empty() ? 0 : int64_t(r.joints.size()) / (sk.joints * 3);
  const auto highlight = condition_frames(r, job.split, job.vqvae.downsample());
  if (!r.codes.empty()) {
    write_npy_i64(dir + "/codes.npy", r.codes.data(), {int64_t(r.codes.size())});
    write_npy_f32(dir + "/features.npy", r.features.data(), {frames, sk.feature_dim});
    write_npy_f32(dir + "/joints.npy", r.joints.data(), {frames, sk.joints, 3});
    if (job.opts.bvh && sk.joints == 22)
      write_bvh(dir + "/motion.bvh", std::vector<double>(r.joints.begin(), r.joints.end()), frames, job.fps);
    if (job.opts.render) {
      RenderOptions ro;
      ro.width = ro.height = job.opts.render_size;
      ro.fps = job.fps;
      ro.title = task_answers_text(r.prompt.task) ? r.answer : r.prompt.text;
      ro.highlight = highlight;
      write_motion_gif(dir + "/motion.gif", r.joints.data(), frames, sk, ro);
      write_motion_strip(dir + "/strip.png", r.joints.data(), frames, sk, ro);
    }
  }
  Json j = Json::object();
  j["name"] = r.prompt.name;
  j["text"] = r.prompt.text;
  j["task"] = task_name(r.prompt.task);
  j["condition"] = Json::array_of(r.prompt.condition);
  j["codes"] = Json::array_of(r.codes);
  j["condition_frames"] = Json::array_of(highlight);
  j["answer"] = r.answer;
  if (task_answers_text(r.prompt.task)) {
    j["caption"] = r.answer;
    write_file_atomically(dir + "/caption.txt", r.answer + "\n");
  }
  // How `answer` lists the codes (docs/formats.md#samplejson); `codes` is in time order.
  j["answer_order"] = layout_name(job.layouts.of(r.prompt.task));
  j["parsed"] = r.strict_ok;
  j["error"] = r.error;
  j["candidate"] = r.candidate;
  j["candidates"] = r.candidates;
  j["frames"] = frames;
  j["motiongpt_version"] = build_version();
  write_file_atomically(dir + "/sample.json", j.dump(2) + "\n");
  return dir;
}

Json sample_index_entry(const SampleResult& r) {
  Json j = Json::object();
  j["name"] = r.prompt.name;
  j["task"] = task_name(r.prompt.task);
  j["text"] = r.prompt.text;
  if (task_answers_text(r.prompt.task)) j["caption"] = r.answer;
  j["parsed"] = r.strict_ok;
  j["codes"] = int64_t(r.codes.size());
  j["dir"] = r.dir;
  return j;
}

void write_sample_index(const std::string& output_dir, const std::vector<Json>& entries) {
  write_file_atomically(output_dir + "/index.json", Json(Json::Array(entries)).dump(2) + "\n");
}

}  // namespace mg
