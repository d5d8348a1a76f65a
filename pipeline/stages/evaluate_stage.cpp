#include <iostream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "pipeline/stages/generate_setup.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/evaluate/evaluate.h"
#include "trainer/evaluate/report.h"

namespace mg {

Stage make_evaluate_stage() {
  Stage s;
  s.name = "evaluate";
  s.summary = "pose consistency (Recon/Vel) and, with evaluator weights, FID / R-Precision / MM-Dist / Diversity";
  s.usage =
      "Generates for the evaluate.split motions (each conditioned task and the text-only\n"
      "prompt of the same caption) and writes <work_dir>/<evaluate.output>/report.{md,json}.";
  s.in_pipeline = true;
  s.sections = {"model", "generate", "vqvae", "instruct", "evaluate"};
  s.excluded_keys = {"vqvae.dir", "vqvae.train"};  // they act through the weights, an input
  s.inputs = [](const Config& c) {
    auto in = generate_inputs(c);
    if (!c.evaluate.evaluator.empty()) in.push_back(c.in_work_dir(c.evaluate.evaluator));
    return in;
  };
  s.outputs = [](const Config& c) {
    return std::vector<std::string>{c.in_work_dir(c.evaluate.output) + "/report.json"};
  };
  s.run = [](const Config& c, const StageArgs&) {
    EvaluateJob job;
    job.generate = make_generate_job(c);
    job.motions_path = c.in_work_dir(c.data.output);
    job.codes_path = c.in_work_dir(c.tokenize.output);
    job.opts = c.evaluate;
    job.opts.evaluator = c.in_work_dir(c.evaluate.evaluator);
    job.instruct = c.instruct;
    job.output_dir = c.in_work_dir(c.evaluate.output);
    EvaluateReport r = run_evaluate(job);
    std::cout << report_markdown(r, "MotionGPT evaluation (" + c.run.name + ")");
    return 0;
  };
  return s;
}

}  // namespace mg
