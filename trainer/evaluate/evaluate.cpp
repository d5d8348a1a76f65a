#include "trainer/evaluate/evaluate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "core/random.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/motion/normalization.h"
#include "dataprep/motion/recovery.h"
#include "dataprep/synthetic/caption_family.h"
#include "trainer/distributed/run_agreed.h"
#include "trainer/evaluate/caption_metrics.h"
#include "trainer/evaluate/condition_match.h"
#include "trainer/evaluate/pose_consistency.h"
#include "trainer/evaluate/report.h"
#include "trainer/evaluate/sharded_answers.h"
#include "trainer/evaluator/evaluator_trainer.h"
#include "trainer/evaluator/metrics.h"
#include "trainer/evaluator/text_motion_evaluator.h"
#include "trainer/generate/sample_writer.h"
#include "trainer/training/stop_signal.h"
#include "trainer/runtime/device.h"
#include "trainer/vqvae/decode.h"

namespace mg {
namespace {

constexpr uint64_t kOrderStream = 31, kRandomCodesStream = 32, kDiversityStream = 34,
                   kMmStream = 35;
constexpr size_t kAnswerChunk = 64;  // prompts answered between progress updates

// A decoded motion in feature units (the evaluator's input) and normalized (Recon's space).
struct Motion {
  std::vector<float> raw, norm;
  int64_t frames = 0;
};

Motion decode(const EvaluationInputs& in, const std::vector<int64_t>& codes) {
  DecodedMotion d = in.decoder->decode(codes);
  Motion m{std::move(d.features), {}, d.frames};
  m.norm = m.raw;
  normalize_rows(m.norm.data(), m.frames, int(in.mean.size()), in.mean, in.std);
  return m;
}

// The reference's fallback for an answer without codes: code 1 repeated.
std::vector<int64_t> codes_or_fallback(const Answer& a, int64_t max_codes) {
  return a.codes.empty() ? std::vector<int64_t>(size_t(max_codes), 1) : a.codes;
}

bool is_predict(TaskKind t) { return t == TaskKind::Predict || t == TaskKind::PredictNoText; }

// Recon / Vel of a pose task's motion against the ground truth at the prompt's condition.
PoseError task_error(const EvalPrompt& p, const FeatureSeq& gen, const FeatureSeq& gt) {
  switch (p.prompt.task) {
    case TaskKind::Init: return initial_pose_error(gen, gt);
    case TaskKind::Last: return last_pose_error(gen, gt);
    case TaskKind::Key: return key_pose_error(gen, gt, p.condition_positions);
    case TaskKind::Inbetween:
    case TaskKind::InbetweenNoText: return inbetween_pose_error(gen, gt);
    case TaskKind::Predict:
    case TaskKind::PredictNoText: return prefix_pose_error(gen, gt, int64_t(p.prompt.condition.size()));
    case TaskKind::T2M:
    case TaskKind::M2T: break;
  }
  throw internal_error(std::string("no pose error for ") + task_name(p.prompt.task));
}

// A motion of report.html from feature rows (frames, D) in feature units.
ReportFigure report_figure(const std::string& label, const std::vector<float>& raw, int64_t frames, int dim,
                           std::vector<int64_t> condition_frames) {
  ReportFigure f;
  f.label = label;
  f.frames = frames;
  f.joints = recover_from_ric(raw.data(), frames, dim);
  f.contacts = contact_bits(raw.data(), frames, dim);
  f.condition_frames = std::move(condition_frames);
  return f;
}

std::string row_name(TaskKind t) {
  switch (t) {
    case TaskKind::T2M: return "Text-only";
    case TaskKind::Init: return "Text + initial pose";
    case TaskKind::Last: return "Text + last pose";
    case TaskKind::Key: return "Text + key poses";
    case TaskKind::Inbetween: return "Text + initial and last poses";
    case TaskKind::Predict: return "Text + first poses";
    case TaskKind::PredictNoText: return "First poses";
    case TaskKind::InbetweenNoText: return "Initial and last poses";
    case TaskKind::M2T: break;
  }
  throw internal_error(std::string("no motion row for ") + task_name(t));
}

// The answers of one part of the evaluation: the stored ones of an earlier run, or
// generated in chunks (advancing the progress line) and stored. nullopt when a stop was
// agreed between two chunks.
std::optional<std::vector<Answer>> answers_of(const std::string& part, AnswerSource& source,
                                              const std::vector<EvalPrompt>& prompts, Progress& progress,
                                              const EvaluateResume& resume) {
  if (resume.store)
    if (auto stored = resume.store->load(part, prompts.size())) {
      spdlog::info("evaluate: {} answers of {} from {}", stored->size(), part, resume.store->path_of(part));
      progress.skip(int64_t(prompts.size()));
      return stored;
    }
  std::vector<Answer> out;
  for (size_t b = 0; b < prompts.size(); b += kAnswerChunk) {
    if (resume.stop && resume.stop()) return std::nullopt;
    const std::vector<EvalPrompt> chunk(prompts.begin() + long(b),
                                        prompts.begin() + long(std::min(prompts.size(), b + kAnswerChunk)));
    for (Answer& a : source.answer(chunk)) out.push_back(std::move(a));
    progress.advance(int64_t(chunk.size()));
  }
  if (resume.store && resume.save) resume.store->save(part, out);
  return out;
}

std::string repeat_part(int64_t rep) {
  char name[32];
  std::snprintf(name, sizeof name, "repeat-%03lld", static_cast<long long>(rep));
  return name;
}

// The evaluator's scores of motion sets against the items' ground truth and captions.
class Scorer {
 public:
  Scorer(TextMotionEvaluator& ev, const std::vector<EvalItem>& items, const EvaluateOptions& o)
      : ev_(ev), items_(items), o_(o) {
    std::vector<MotionView> views;
    for (const auto& it : items) views.push_back({it.raw.data(), it.frames, ev.feature_dim()});
    gt_ = ev.embed_motions(views);
  }

  // The captions of a repeat and the order its R-Precision pools are cut from.
  void begin_repeat(const std::vector<size_t>& captions, uint64_t order_seed) {
    std::vector<std::vector<TaggedWord>> words;
    for (size_t i = 0; i < items_.size(); ++i) words.push_back(items_[i].words[captions[i]]);
    texts_ = ev_.embed_texts(words);
    SplitMix64 rng(order_seed);
    order_ = torch::tensor(shuffled_range(int64_t(items_.size()), rng));
  }

  torch::Tensor embed(const std::vector<Motion>& motions) const {
    std::vector<MotionView> views;
    for (const auto& m : motions) views.push_back({m.raw.data(), m.frames, ev_.feature_dim()});
    return ev_.embed_motions(views);
  }

  // FID against the ground truth (none for the real row: it is the reference, and FID
  // between two halves of a few hundred motions measures the sample size, not the
  // motions), R-Precision and MM-Dist against the repeat's captions, Diversity.
  std::map<std::string, double> score(const torch::Tensor& emb, uint64_t seed, bool real) const {
    std::map<std::string, double> m = retrieval(texts_, emb);
    if (!real) m["FID"] = frechet_distance(gt_, emb);
    m["Diversity"] = diversity(emb, int(o_.diversity_pairs), seed_for(seed, {kDiversityStream}));
    return m;
  }

  const torch::Tensor& ground_truth() const { return gt_; }

  // R-Precision and MM-Dist of generated captions against the motions they describe
  // (TM2T's captioning protocol), in the repeat's pools.
  std::map<std::string, double> score_captions(const std::vector<std::string>& captions) const {
    std::vector<std::vector<TaggedWord>> words;
    for (const std::string& c : captions) words.push_back(caption_words(c, ""));
    return retrieval(ev_.embed_texts(words), gt_);
  }
  // The same for the repeat's reference captions: the ceiling.
  std::map<std::string, double> score_reference_captions() const { return retrieval(texts_, gt_); }

 private:
  // Texts against motions, item i's text with item i's motion, in the repeat's pools.
  std::map<std::string, double> retrieval(const torch::Tensor& texts, const torch::Tensor& motions) const {
    const RetrievalScore r = score_retrieval(texts.index_select(0, order_), motions.index_select(0, order_),
                                             int(o_.batch), "evaluate.batch");
    return {{"R-Precision top-1", r.top1}, {"R-Precision top-2", r.top2}, {"R-Precision top-3", r.top3},
            {"MM-Dist", r.mm_dist}};
  }

  TextMotionEvaluator& ev_;
  const std::vector<EvalItem>& items_;
  const EvaluateOptions& o_;
  torch::Tensor gt_, texts_, order_;
};

struct TaskAccum {
  std::vector<double> recon, vel, recon_text, vel_text, recon_vq, vel_vq, reproduced, gap_closed;
  std::vector<double> rest, rest_text, rest_vq;  // predict: the generated part
  int64_t failures = 0, failures_text = 0;
};

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}

MetricValue over_repeats(const std::vector<double>& v) {
  const MeanInterval m = mean_interval(v);
  return {m.mean, m.interval};
}

EvaluateReport stopped_report() {
  EvaluateReport r;
  r.stopped = true;
  return r;
}

// Metric -> its value per repeat, for the generated and the reference captions.
struct CaptionAccum {
  std::map<std::string, std::vector<double>> generated, reference;
};

// One repeat's captions (m2t answers, in item order) scored into `acc`, the first
// `samples` kept for the report.
void score_caption_repeat(const EvaluationInputs& in, const std::vector<Answer>& said, const Scorer* scorer,
                          int64_t samples, CaptionAccum& accum, CaptionEvaluation& out) {
  std::map<std::string, std::vector<double>>& acc = accum.generated;
  std::vector<std::string> generated;
  std::vector<std::vector<std::string>> references;
  for (size_t i = 0; i < said.size(); ++i) {
    generated.push_back(said[i].text);
    references.push_back(in.items[i].captions);
  }
  const CaptionScores s = score_captions(generated, references);
  acc["BLEU-1"].push_back(s.bleu1);
  acc["BLEU-4"].push_back(s.bleu4);
  acc["ROUGE-L"].push_back(s.rouge_l);
  acc["CIDEr"].push_back(s.cider);
  if (in.caption_families) {
    double hits = 0;
    for (size_t i = 0; i < said.size(); ++i) {
      const std::string truth = caption_family(in.items[i].captions[0]);
      hits += !truth.empty() && caption_family(generated[i]) == truth;
    }
    acc["Family match"].push_back(hits / double(said.size()));
  }
  if (scorer) {
    for (const auto& [k, v] : scorer->score_captions(generated)) acc[k].push_back(v);
    for (const auto& [k, v] : scorer->score_reference_captions()) accum.reference[k].push_back(v);
  }
  for (size_t i = 0; i < said.size() && int64_t(i) < samples; ++i) {
    CaptionEvaluation::Sample c{generated[i], in.items[i].captions, "", ""};
    if (in.caption_families) c.family = caption_family(c.generated), c.truth_family = caption_family(c.references[0]);
    out.samples.push_back(std::move(c));
  }
}

}  // namespace

EvaluateReport evaluate_answers(const EvaluationInputs& in, AnswerSource& source, const EvaluateOptions& o,
                                const InstructOptions& instruct, const EvaluateResume& resume) {
  const ConditionSplit split = condition_split(instruct);
  std::vector<TaskKind> tasks;  // the pose tasks
  bool caption_task = false;
  for (const auto& t : o.tasks) {
    const TaskKind k = parse_task(t);
    if (k == TaskKind::T2M) throw bad_input("lists t2m, which is always evaluated").field("evaluate.tasks");
    if (k == TaskKind::M2T) caption_task = true;
    else tasks.push_back(k);
  }
  const std::vector<EvalItem>& items = in.items;
  const size_t n = items.size(), stride = tasks.size() + 1;
  const int dim = int(in.mean.size());
  std::unique_ptr<Scorer> scorer;
  EvaluateReport report;
  report.items = int64_t(n);
  report.repeats = o.repeats;
  report.split = o.split;
  report.pool = o.batch;
  if (!in.evaluator) {
    report.evaluator_note = "No evaluator is configured (evaluate.evaluator), so FID, R-Precision, MM-Dist, "
                            "Diversity and MultiModality were not computed: train one with evaluator-train "
                            "(evaluator_train.enabled) or install the released one with evaluator-import.";
  } else if (int64_t(n) < o.batch) {
    report.evaluator_note = "The split has " + std::to_string(n) + " motions, fewer than one R-Precision pool of " +
                            std::to_string(o.batch) + " (evaluate.batch): the evaluator metrics were not computed.";
  } else {
    scorer = std::make_unique<Scorer>(*in.evaluator, items, o);
  }
  const bool mm = scorer && o.mm_texts > 0;
  if (mm && o.mm_generations < o.mm_pairs)
    throw bad_input("MultiModality draws evaluate.mm_pairs (" + std::to_string(o.mm_pairs) +
                    ") pairs among each text's generations, but there are " + std::to_string(o.mm_generations))
        .field("evaluate.mm_generations")
        .hint("set evaluate.mm_generations >= evaluate.mm_pairs, or evaluate.mm_texts: 0");
  const int64_t mm_items = std::min<int64_t>(o.mm_texts, int64_t(n));
  const int64_t caption_rounds = caption_task ? (in.greedy_captions ? 1 : o.repeats) : 0;
  Progress progress("evaluate",
                    (o.repeats * int64_t(stride) + caption_rounds) * int64_t(n) +
                        (mm ? mm_items * o.mm_generations * int64_t(stride) : 0),
                    "answers");
  CaptionAccum caption_acc;
  std::optional<std::vector<Answer>> said;  // the captions; repeat 0's are kept when in.greedy_captions

  // The floor: the VQ-VAE's own reconstruction of the ground-truth codes.
  std::vector<Motion> floor;
  for (const auto& it : items) floor.push_back(decode(in, it.codes));
  const torch::Tensor floor_emb = scorer ? scorer->embed(floor) : torch::Tensor();

  std::map<std::string, std::map<std::string, std::vector<double>>> rows;  // row -> metric -> per repeat
  std::vector<TaskAccum> acc(tasks.size());
  for (int64_t rep = 0; rep < o.repeats; ++rep) {
    const std::vector<EvalPrompt> prompts = repeat_prompts(items, tasks, rep, in.seed, instruct);
    const std::optional<std::vector<Answer>> answered = answers_of(repeat_part(rep), source, prompts, progress, resume);
    if (!answered) return stopped_report();
    const std::vector<Answer>& answers = *answered;
    std::vector<Motion> motions;
    for (const Answer& a : answers) motions.push_back(decode(in, codes_or_fallback(a, in.max_codes)));
    std::vector<std::vector<double>> recon(tasks.size()), vel(tasks.size()), recon_t(tasks.size()),
        vel_t(tasks.size()), recon_f(tasks.size()), vel_f(tasks.size()), hit(tasks.size()), rest(tasks.size()),
        rest_t(tasks.size()), rest_f(tasks.size());
    for (size_t i = 0; i < n; ++i) {
      const FeatureSeq gt{items[i].features.data(), items[i].frames, dim};
      const FeatureSeq fl{floor[i].norm.data(), floor[i].frames, dim};
      const Motion& text = motions[i * stride];
      const FeatureSeq text_seq{text.norm.data(), text.frames, dim};
      for (size_t k = 0; k < tasks.size(); ++k) {
        const EvalPrompt& p = prompts[i * stride + 1 + k];
        const Answer& a = answers[i * stride + 1 + k];
        const Motion& g = motions[i * stride + 1 + k];
        const PoseError c = task_error(p, {g.norm.data(), g.frames, dim}, gt);
        const PoseError t = task_error(p, text_seq, gt);
        const PoseError f = task_error(p, fl, gt);
        recon[k].push_back(c.recon), vel[k].push_back(c.vel);
        recon_t[k].push_back(t.recon), vel_t[k].push_back(t.vel);
        recon_f[k].push_back(f.recon), vel_f[k].push_back(f.vel);
        if (is_predict(tasks[k])) {
          const int64_t given = int64_t(p.prompt.condition.size());
          rest[k].push_back(continuation_pose_error({g.norm.data(), g.frames, dim}, gt, given).recon);
          rest_t[k].push_back(continuation_pose_error(text_seq, gt, given).recon);
          rest_f[k].push_back(continuation_pose_error(fl, gt, given).recon);
        }
        const bool ok = reproduces_condition(tasks[k], a.codes, p.prompt.condition, split);
        hit[k].push_back(ok ? 1.0 : 0.0);
        acc[k].failures += !a.parsed;
        acc[k].failures_text += !answers[i * stride].parsed;
        if (rep == 0 && int64_t(i) < o.report_samples) {
          SampleAnswer s{task_name(tasks[k]), p.prompt.text, p.prompt.condition, a.codes, items[i].codes, ok, a.parsed,
                         condition_windows(tasks[k], a.codes, p.prompt.condition, split), {}};
          const int64_t codes = int64_t(items[i].codes.size());
          const int d = codes > 0 ? int(items[i].frames / codes) : 4;
          s.figures.push_back(report_figure("ground truth", items[i].raw, items[i].frames, dim,
                                            frames_of_windows(p.condition_positions, d)));
          const std::vector<int64_t> shown = codes_or_fallback(a, in.max_codes);
          s.figures.push_back(report_figure("with the condition", g.raw, g.frames, dim,
                                            condition_frames(tasks[k], shown, p.prompt.condition, split, d)));
          s.figures.push_back(report_figure("text-only", text.raw, text.frames, dim, {}));
          report.samples.push_back(std::move(s));
        }
      }
    }
    for (size_t k = 0; k < tasks.size(); ++k) {
      TaskAccum& t = acc[k];
      t.recon.push_back(mean_of(recon[k]));
      t.vel.push_back(mean_of(vel[k]));
      t.recon_text.push_back(mean_of(recon_t[k]));
      t.vel_text.push_back(mean_of(vel_t[k]));
      t.recon_vq.push_back(mean_of(recon_f[k]));
      t.vel_vq.push_back(mean_of(vel_f[k]));
      t.reproduced.push_back(mean_of(hit[k]));
      if (is_predict(tasks[k])) {
        t.rest.push_back(mean_of(rest[k]));
        t.rest_text.push_back(mean_of(rest_t[k]));
        t.rest_vq.push_back(mean_of(rest_f[k]));
      }
      const double gap = t.recon_text.back() - t.recon_vq.back();
      t.gap_closed.push_back(gap > 0 ? (t.recon_text.back() - t.recon.back()) / gap : 0.0);
    }
    if (scorer) {
      std::vector<size_t> captions;
      for (size_t i = 0; i < n; ++i) captions.push_back(prompts[i * stride].caption);
      scorer->begin_repeat(captions, seed_for(in.seed, {kOrderStream, uint64_t(rep)}));
    }
    if (caption_task) {
      if (!said || !in.greedy_captions) {
        said = answers_of(repeat_part(rep) + "-m2t", source, caption_prompts(items, rep, in.seed, instruct), progress,
                          resume);
        if (!said) return stopped_report();
        for (const Answer& a : *said) report.captions.parse_failures += !a.parsed;
      }
      score_caption_repeat(in, *said, scorer.get(), rep == 0 ? o.report_samples : 0, caption_acc, report.captions);
    }
    if (!scorer) continue;
    const uint64_t rep_seed = seed_for(in.seed, {uint64_t(rep)});
    auto add = [&](const std::string& row, const std::map<std::string, double>& m) {
      for (const auto& [k, v] : m) rows[row][k].push_back(v);
    };
    add("Real motion", scorer->score(scorer->ground_truth(), rep_seed, true));
    add("VQ-VAE reconstruction", scorer->score(floor_emb, rep_seed, false));
    std::vector<Motion> random;
    for (size_t i = 0; i < n; ++i) {
      SplitMix64 rng(in.seed, {kRandomCodesStream, uint64_t(rep), uint64_t(i)});
      std::vector<int64_t> codes(items[i].codes.size());
      for (int64_t& c : codes) c = int64_t(rng.below(uint64_t(in.decoder->nb_code())));
      random.push_back(decode(in, codes));
    }
    add("Random codes", scorer->score(scorer->embed(random), rep_seed, false));
    for (size_t k = 0; k < stride; ++k) {
      std::vector<Motion> set;
      for (size_t i = 0; i < n; ++i) set.push_back(motions[i * stride + k]);
      add(row_name(k == 0 ? TaskKind::T2M : tasks[k - 1]), scorer->score(scorer->embed(set), rep_seed, false));
    }
  }

  if (scorer) {
    for (const char* name : {"Real motion", "VQ-VAE reconstruction", "Random codes"}) {
      MotionRow row{name, "", {}};
      for (const auto& [k, v] : rows[name]) row.metrics[k] = over_repeats(v);
      report.rows.push_back(row);
    }
    for (size_t k = 0; k < stride; ++k) {
      const TaskKind task = k == 0 ? TaskKind::T2M : tasks[k - 1];
      MotionRow row{row_name(task), task_name(task), {}};
      for (const auto& [m, v] : rows[row_name(task)]) row.metrics[m] = over_repeats(v);
      if (mm) {
        SplitMix64 rng(in.seed, {kMmStream, uint64_t(task)});
        std::vector<size_t> chosen;
        for (int64_t i : shuffled_range(int64_t(n), rng))
          if (int64_t(chosen.size()) < mm_items) chosen.push_back(size_t(i));
        const auto prompts = multimodality_prompts(items, chosen, task, o.mm_generations, in.seed, instruct);
        const auto answered = answers_of(std::string("multimodality-") + task_name(task), source, prompts, progress, resume);
        if (!answered) return stopped_report();
        std::vector<Motion> set;
        for (const Answer& a : *answered) set.push_back(decode(in, codes_or_fallback(a, in.max_codes)));
        auto emb = scorer->embed(set);
        const double v = multimodality(emb.view({mm_items, o.mm_generations, emb.size(1)}), int(o.mm_pairs),
                                       seed_for(in.seed, {kMmStream, uint64_t(task), 1}));
        row.metrics["MultiModality"] = {v, 0.0};
      }
      report.rows.push_back(row);
    }
  }
  progress.finish();
  if (caption_task) {
    CaptionEvaluation& c = report.captions;
    c.measured = true;
    c.asked_once = in.greedy_captions;
    c.items = int64_t(n);
    for (const auto& [name, v] : caption_acc.generated) c.metrics[name] = over_repeats(v);
    for (const auto& [name, v] : caption_acc.reference) c.reference[name] = over_repeats(v);
  }
  for (size_t k = 0; k < tasks.size(); ++k) {
    const TaskAccum& a = acc[k];
    TaskConsistency t;
    t.task = task_name(tasks[k]);
    t.items = int64_t(n);
    t.recon = over_repeats(a.recon);
    t.vel = over_repeats(a.vel);
    t.recon_text = over_repeats(a.recon_text);
    t.vel_text = over_repeats(a.vel_text);
    t.recon_vq = over_repeats(a.recon_vq);
    t.vel_vq = over_repeats(a.vel_vq);
    t.reproduced = over_repeats(a.reproduced);
    t.gap_closed = over_repeats(a.gap_closed);
    t.has_continuation = is_predict(tasks[k]);
    t.recon_rest = over_repeats(a.rest);
    t.recon_rest_text = over_repeats(a.rest_text);
    t.recon_rest_vq = over_repeats(a.rest_vq);
    t.parse_failures = a.failures;
    t.parse_failures_text = a.failures_text;
    report.tasks.push_back(t);
  }
  return report;
}

EvaluateReport run_evaluate(const EvaluateJob& job, Communicator& comm) {
  EvaluationInputs in;
  std::unique_ptr<MotionGenerator> generator;
  std::unique_ptr<TextMotionEvaluator> evaluator;
  run_agreed(comm, [&] {
    const MotionsFile motions = read_motions_index(job.motions_path);
    const CodesFile codes = read_codes(job.codes_path);
    in.items = select_eval_items(motions, MotionRowsReader(job.motions_path, motions), codes, job.opts, job.codes_path);
    generator = std::make_unique<MotionGenerator>(job.generate);
    if (!job.opts.evaluator.empty())
      evaluator = std::make_unique<TextMotionEvaluator>(evaluator_files(job.opts.evaluator), motions.feature_dim,
                                                        resolve_device(job.generate.device));
  });
  in.decoder = &generator->decoder();
  in.evaluator = evaluator.get();
  in.mean = job.generate.mean;
  in.std = job.generate.std;
  in.max_codes = job.generate.opts.max_codes;
  in.seed = job.generate.seed;
  in.caption_families = job.caption_families;
  in.greedy_captions = job.generate.opts.caption_temperature == 0;
  GeneratorAnswers generated(*generator);
  ShardedAnswers answers(generated, comm);
  if (comm.is_root())
    spdlog::info("evaluate: {} {} motions x {} repeats, tasks t2m + {}, {} rank{}", in.items.size(), job.opts.split,
                 job.opts.repeats, fmt::join(job.opts.tasks, ", "), comm.size(), comm.size() > 1 ? "s" : "");
  install_stop_handlers();
  const AnswerStore store(job.output_dir + "/partial", job.fingerprint);
  EvaluateResume resume;
  resume.store = job.fingerprint.empty() ? nullptr : &store;
  resume.save = comm.is_root();
  resume.stop = [&comm] {
    int64_t stop = stop_requested() ? 1 : 0;
    comm.allreduce_max(&stop, 1);
    return stop > 0;
  };
  EvaluateReport report = evaluate_answers(in, answers, job.opts, job.instruct, resume);
  if (report.stopped) {
    if (comm.is_root())
      spdlog::warn("evaluate: stop requested (signal {}); the finished parts are in {}/partial", stop_signal_number(),
                   job.output_dir);
    return report;
  }
  if (comm.is_root()) {
    write_report(job.output_dir, report, {&skeleton_by_name(job.generate.skeleton), job.generate.fps, job.curves});
    store.remove_all();
  }
  return report;
}

}  // namespace mg
