// `motiongpt evaluate`: the paper's metrics over generated motions (trainer/evaluate/).
// Every rank of an MPI job answers its share of the prompts; with evaluate.ranks > 1 and
// no MPI launcher it re-executes itself under mpirun, like finetune.
#include <iostream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "pipeline/stages/generate_setup.h"
#include "pipeline/stages/mpi_launch.h"
#include "pipeline/stages/runner.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/distributed/communicator.h"
#include "trainer/evaluate/evaluate.h"
#include "trainer/evaluate/report.h"

namespace mg {

namespace {

int run_evaluate_stage(const Config& c, const StageArgs&) {
  const std::string output_dir = c.in_work_dir(c.evaluate.output);
  const RankLaunch launch{"evaluate", c.evaluate.ranks, c.evaluate.mpirun, "evaluate.mpirun",
                          output_dir + "/config.yaml", {}};
  return run_on_ranks(c, launch, [&](Communicator& comm) {
    EvaluateJob job;
    job.generate = make_generate_job(c);
    job.motions_path = c.in_work_dir(c.data.output);
    job.codes_path = c.in_work_dir(c.tokenize.output);
    job.opts = c.evaluate;
    job.opts.evaluator = c.in_work_dir(c.evaluate.evaluator);
    job.instruct = c.instruct;
    job.caption_families = c.data.source == "synthetic";
    job.output_dir = output_dir;
    if (comm.is_root()) job.curves = training_curves_of(c);
    // Stored answers are reused only by a run whose answers would be the same ones.
    if (comm.is_root()) job.fingerprint = stage_fingerprint(make_evaluate_stage(), c);
    broadcast_string(comm, job.fingerprint);
    EvaluateReport r = run_evaluate(job, comm);
    if (r.stopped) return kExitStopped;
    if (comm.is_root()) {
      std::cout << report_markdown(r, "MotionGPT evaluation (" + c.run.name + ")");
      spdlog::info("evaluate: open {}/report.html to watch the samples beside their ground truth", output_dir);
    }
    return kExitOk;
  });
}

}  // namespace

Stage make_evaluate_stage() {
  Stage s;
  s.name = "evaluate";
  s.summary = "pose consistency (Recon/Vel) and, with evaluator weights, FID / R-Precision / MM-Dist / Diversity";
  s.usage =
      "Generates for the evaluate.split motions (each conditioned task and the text-only\n"
      "prompt of the same caption) and writes <work_dir>/<evaluate.output>/report.{md,json}.\n"
      "Run it as `mpirun -np N motiongpt evaluate --config FILE`, or set evaluate.ranks: the\n"
      "ranks share the prompts and the report is the one of a single rank.\n"
      "SIGTERM/SIGINT: the current chunk of prompts ends, exit 75; each finished repeat is\n"
      "kept in <output>/partial/, and the same command again continues from there.";
  s.in_pipeline = true;
  s.sections = {"model", "generate", "vqvae", "instruct", "evaluate"};
  // The weights act through the files (inputs); the ranks and the launcher never change
  // the report.
  s.excluded_keys = {"vqvae.dir", "vqvae.train", "evaluate.ranks", "evaluate.mpirun", "generate.ranks",
                     "generate.mpirun"};
  s.inputs = [](const Config& c) {
    auto in = generate_inputs(c);
    if (!c.evaluate.evaluator.empty()) in.push_back(c.in_work_dir(c.evaluate.evaluator));
    return in;
  };
  s.outputs = [](const Config& c) {
    return std::vector<std::string>{c.in_work_dir(c.evaluate.output) + "/report.json"};
  };
  s.run = run_evaluate_stage;
  return s;
}

}  // namespace mg
