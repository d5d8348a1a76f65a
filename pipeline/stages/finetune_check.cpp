#include "pipeline/stages/finetune_check.h"

#include <algorithm>

#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/instructions_file.h"
#include "dataprep/h5/motions_file.h"
#include "pipeline/stages/generate_setup.h"
#include "trainer/evaluate/evaluate.h"
#include "trainer/evaluator/evaluator_trainer.h"
#include "trainer/evaluator/text_motion_evaluator.h"
#include "trainer/runtime/device.h"

namespace mg {

namespace {

// What the check loads once: the items, the evaluator and, for the live model, a generator.
struct CheckState {
  GenerateJob job;
  EvaluateOptions opts;
  InstructOptions instruct;
  std::vector<EvalItem> items;
  std::unique_ptr<TextMotionEvaluator> evaluator;
  std::unique_ptr<MotionGenerator> generator;
};

double mean_of_tasks(const EvaluateReport& r, MetricValue TaskConsistency::*field) {
  double s = 0;
  for (const auto& t : r.tasks) s += (t.*field).mean;
  return r.tasks.empty() ? 0 : s / double(r.tasks.size());
}

}  // namespace

GenerationCheck make_generation_check(const Config& c) {
  if (c.finetune.eval_every == 0) return nullptr;
  auto state = std::make_shared<CheckState>();
  return [state, c](std::shared_ptr<LlamaModel> model) {
    CheckState& s = *state;
    if (!s.generator) {
      s.job = make_generate_job(c);
      // The check follows the model itself: one answer per prompt, no key candidates.
      s.job.opts.key_candidates = 1;
      s.opts = c.evaluate;
      s.opts.split = "val";
      s.opts.max_items = c.finetune.eval_items;
      s.opts.repeats = 1;
      s.opts.mm_texts = 0;
      s.opts.report_samples = 0;
      // Captions have no condition to reproduce: the check measures the motion tasks.
      s.opts.tasks.erase(std::remove_if(s.opts.tasks.begin(), s.opts.tasks.end(),
                                        [](const std::string& t) { return task_answers_text(parse_task(t)); }),
                         s.opts.tasks.end());
      s.instruct = c.instruct;
      const MotionsFile motions = read_motions_index(c.in_work_dir(c.data.output));
      s.items = select_eval_items(motions, MotionRowsReader(c.in_work_dir(c.data.output), motions),
                                  read_codes(c.in_work_dir(c.tokenize.output)), s.opts, c.in_work_dir(c.tokenize.output));
      if (!c.evaluate.evaluator.empty())
        s.evaluator = std::make_unique<TextMotionEvaluator>(evaluator_files(c.in_work_dir(c.evaluate.evaluator)),
                                                            motions.feature_dim, resolve_device(c.run.device));
      s.generator = std::make_unique<MotionGenerator>(s.job, model);
    }
    EvaluationInputs in;
    in.items = s.items;
    in.decoder = &s.generator->decoder();
    in.evaluator = s.evaluator.get();
    in.mean = s.job.mean;
    in.std = s.job.std;
    in.max_codes = s.job.opts.max_codes;
    in.seed = s.job.seed;
    GeneratorAnswers answers(*s.generator);
    const EvaluateReport r = evaluate_answers(in, answers, s.opts, s.instruct);
    std::map<std::string, double> out = {{"val_reproduced", mean_of_tasks(r, &TaskConsistency::reproduced)},
                                         {"val_gap_closed", mean_of_tasks(r, &TaskConsistency::gap_closed)}};
    for (const MotionRow& row : r.rows)
      if (row.task == "t2m") out["val_r_precision_top3"] = row.metrics.at("R-Precision top-3").mean;
    return out;
  };
}

std::vector<std::string> generation_check_inputs(const Config& c) {
  if (c.finetune.eval_every == 0) return {};
  std::vector<std::string> in = {c.in_work_dir(c.data.output), c.in_work_dir(c.tokenize.output),
                                 generate_inputs(c)[2]};
  if (!c.evaluate.evaluator.empty()) in.push_back(c.in_work_dir(c.evaluate.evaluator));
  return in;
}

}  // namespace mg
