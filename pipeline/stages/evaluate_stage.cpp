#include <iostream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "pipeline/stages/generate_setup.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/evaluate/evaluate.h"
#include "trainer/evaluate/evaluator_import.h"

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
    for (std::string* p : {&job.opts.evaluator, &job.opts.evaluator_mean, &job.opts.evaluator_std,
                           &job.opts.glove_vectors, &job.opts.glove_words})
      *p = c.in_work_dir(*p);
    job.instruct = c.instruct;
    job.output_dir = c.in_work_dir(c.evaluate.output);
    EvaluateReport r = run_evaluate(job);
    std::cout << report_markdown(r, "MotionGPT evaluation (" + c.run.name + ")");
    return 0;
  };
  return s;
}

Stage make_evaluator_import_command() {
  Stage s;
  s.name = "evaluator-import";
  s.summary = "check a converted T2M evaluator (safetensors) and install it for evaluate";
  s.usage =
      "Every tensor name and shape is checked against the text, motion and movement\n"
      "encoders; the file is then copied to --out (default <work_dir>/evaluator.safetensors).";
  s.writes_work_dir = true;
  s.flags = {{"weights", "converted evaluator safetensors", true, ""},
             {"out", "destination", true, ""}};
  s.run = [](const Config& c, const StageArgs& a) {
    if (!a.has("weights")) throw bad_input("missing --weights FILE").field("evaluator-import");
    const std::string out = a.has("out") ? a.get("out") : c.in_work_dir("evaluator.safetensors");
    const int dim = c.data.source == "kit" ? 251 : 263;
    int64_t tensors = import_evaluator(a.get("weights"), out, dim);
    spdlog::info("evaluator-import: {} tensors checked, written to {}", tensors, out);
    return 0;
  };
  return s;
}

}  // namespace mg
