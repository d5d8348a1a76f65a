#include "trainer/evaluate/evaluate.h"

#include <spdlog/spdlog.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/instruct/conditions.h"
#include "core/random.h"
#include "trainer/evaluate/evaluate_items.h"
#include "trainer/evaluate/metrics.h"
#include "trainer/evaluate/pose_consistency.h"
#include "trainer/evaluate/report.h"
#include "trainer/vqvae/motion_norm.h"
#include "trainer/vqvae/decode.h"

namespace mg {
namespace {

// The reference's fallback for an answer without codes (section 6): code 1 repeated.
std::vector<float> features_or_fallback(const SampleResult& r, const EvaluateJob& job,
                                        const MotionDecoder& decoder, int64_t& frames) {
  std::vector<float> f = r.features;
  if (f.empty()) f = decoder.decode(std::vector<int64_t>(size_t(job.generate.opts.max_codes), 1)).features;
  const int dim = int(job.generate.mean.size());
  frames = int64_t(f.size()) / dim;
  normalize_rows(f.data(), frames, dim, job.generate.mean, job.generate.std);
  return f;
}

PoseError task_error(TaskKind task, const FeatureSeq& gen, const FeatureSeq& gt,
                     const std::vector<int64_t>& key_positions) {
  switch (task) {
    case TaskKind::Init: return initial_pose_error(gen, gt);
    case TaskKind::Last: return last_pose_error(gen, gt);
    case TaskKind::Key: return key_pose_error(gen, gt, key_positions);
    case TaskKind::Inbetween: return inbetween_pose_error(gen, gt);
    case TaskKind::T2M: break;
  }
  throw internal_error("no pose error for t2m");
}

struct Accum {
  std::vector<double> recon, vel, recon_text, vel_text, recon_vq, vel_vq;
  int64_t failures = 0, failures_text = 0, items = 0;
};

}  // namespace

EvaluateReport run_evaluate(const EvaluateJob& job) {
  const MotionsFile motions = read_motions(job.motions_path);
  const CodesFile codes = read_codes(job.codes_path);
  std::vector<EvalItem> items = select_eval_items(motions, codes, job.opts, job.codes_path);
  std::vector<TaskKind> tasks;
  for (const auto& t : job.opts.tasks) {
    TaskKind k = parse_task(t);
    if (k == TaskKind::T2M) throw bad_input("evaluate.tasks lists t2m: pose consistency needs a condition").field("evaluate.tasks");
    tasks.push_back(k);
  }
  const int dim = int(job.generate.mean.size());
  std::vector<Accum> acc(tasks.size());
  EvaluateReport report;
  report.items = int64_t(items.size());
  report.repeats = job.opts.repeats;
  const MotionDecoder decoder(job.generate.vqvae_weights, job.generate.vqvae, job.generate.mean,
                              job.generate.std, job.generate.device);
  std::vector<std::vector<float>> vq_floor(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    DecodedMotion m = decoder.decode(items[i].codes);
    vq_floor[i] = m.features;
    normalize_rows(vq_floor[i].data(), m.frames, dim, job.generate.mean, job.generate.std);
  }
  for (int64_t rep = 0; rep < job.opts.repeats; ++rep) {
    std::vector<PromptSpec> prompts;
    std::vector<std::vector<int64_t>> keys;  // key positions per (item, task)
    for (size_t i = 0; i < items.size(); ++i) {
      prompts.push_back({"i" + std::to_string(i) + "_text", items[i].caption, TaskKind::T2M, {}});
      for (TaskKind t : tasks) {
        SplitMix64 rng(job.generate.seed + uint64_t(rep), {uint64_t(i), uint64_t(t)});
        std::vector<int16_t> c16(items[i].codes.begin(), items[i].codes.end());
        std::vector<size_t> pos;
        if (t == TaskKind::Key) pos = sample_key_positions(c16.size(), job.instruct.key_min, job.instruct.key_max, rng);
        std::vector<int64_t> cond;
        if (t == TaskKind::Key) for (size_t p : pos) cond.push_back(items[i].codes[p]);
        else for (int16_t c : choose_condition(t, c16.data(), c16.size(), job.instruct, rng)) cond.push_back(c);
        prompts.push_back({"i" + std::to_string(i) + "_" + task_name(t), items[i].caption, t, cond});
        keys.emplace_back(pos.begin(), pos.end());
      }
    }
    GenerateJob gen = job.generate;
    gen.seed = job.generate.seed + uint64_t(rep) * 7919;
    auto results = run_generate(gen, prompts, /*write_files=*/false);
    const size_t stride = tasks.size() + 1;
    for (size_t i = 0; i < items.size(); ++i) {
      FeatureSeq gt{items[i].features.data(), int64_t(items[i].features.size()) / dim, dim};
      FeatureSeq floor{vq_floor[i].data(), int64_t(vq_floor[i].size()) / dim, dim};
      int64_t tf = 0;
      const SampleResult& text_only = results[i * stride];
      std::vector<float> text_feats = features_or_fallback(text_only, job, decoder, tf);
      FeatureSeq text_seq{text_feats.data(), tf, dim};
      for (size_t k = 0; k < tasks.size(); ++k) {
        const SampleResult& r = results[i * stride + 1 + k];
        int64_t gf = 0;
        std::vector<float> g = features_or_fallback(r, job, decoder, gf);
        const auto& key_pos = keys[i * tasks.size() + k];
        PoseError c = task_error(tasks[k], {g.data(), gf, dim}, gt, key_pos);
        PoseError t = task_error(tasks[k], text_seq, gt, key_pos);
        PoseError v = task_error(tasks[k], floor, gt, key_pos);
        Accum& a = acc[k];
        a.recon.push_back(c.recon); a.vel.push_back(c.vel);
        a.recon_text.push_back(t.recon); a.vel_text.push_back(t.vel);
        a.recon_vq.push_back(v.recon); a.vel_vq.push_back(v.vel);
        a.failures += !r.strict_ok;
        a.failures_text += !text_only.strict_ok;
        a.items += 1;
      }
    }
  }
  for (size_t k = 0; k < tasks.size(); ++k)
    report.tasks.push_back(summarize_consistency(task_name(tasks[k]), acc[k].recon, acc[k].vel,
                                                 acc[k].recon_text, acc[k].vel_text, acc[k].recon_vq,
                                                 acc[k].vel_vq, acc[k].failures, acc[k].failures_text,
                                                 int64_t(items.size())));
  add_evaluator_metrics(job, motions, items, report);
  write_report(job.output_dir, report);
  return report;
}

}  // namespace mg
