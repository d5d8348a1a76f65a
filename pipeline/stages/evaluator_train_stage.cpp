// `motiongpt evaluator-train`: a text-motion evaluator for datasets without a released one
// (trainer/evaluator/evaluator_trainer.h), run data-parallel by every rank of an MPI job;
// with evaluator_train.ranks > 1 and no MPI launcher it re-executes itself under mpirun.
// `motiongpt evaluator-import` installs a released evaluator in the same folder layout.
#include "core/error.h"
#include "core/log.h"
#include "pipeline/stages/mpi_launch.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/distributed/communicator.h"
#include "trainer/evaluator/evaluator_import.h"
#include "trainer/evaluator/evaluator_trainer.h"
#include "trainer/training/training_curves.h"

namespace mg {

namespace {

std::string evaluator_dir(const Config& c) { return c.in_work_dir(c.evaluator_train.output); }
std::string motions_of(const Config& c) {
  return c.in_work_dir(c.evaluator_train.motions.empty() ? c.data.output : c.evaluator_train.motions);
}

// Keys that cannot change the trained evaluator; a resume also allows more steps.
const std::vector<std::string> kNotInResult = {
    "evaluator_train.enabled", "evaluator_train.motions", "evaluator_train.output", "evaluator_train.val_every",
    "evaluator_train.log_every", "evaluator_train.checkpoint_every", "evaluator_train.keep_last",
    "evaluator_train.resume", "evaluator_train.allow_resume_mismatch", "evaluator_train.ranks",
    "evaluator_train.mpirun"};

std::string resume_fingerprint(const Config& c) {
  std::vector<std::string> excluded = kNotInResult;
  excluded.push_back("evaluator_train.steps");
  return result_config_text(c, {"evaluator_train"}, excluded) + "run.seed: " + std::to_string(c.run.seed) + "\n";
}

int run_evaluator_train(const Config& c, const StageArgs& args) {
  if (!c.evaluator_train.enabled) {
    spdlog::info("evaluator-train: evaluator_train.enabled is off (evaluate uses evaluate.evaluator: '{}')",
                 c.evaluate.evaluator);
    return kExitOk;
  }
  std::vector<std::string> extra;
  if (!args.get("resume").empty()) extra.insert(extra.end(), {"--resume", args.get("resume")});
  const RankLaunch launch{"evaluator-train", c.evaluator_train.ranks, c.evaluator_train.mpirun,
                          "evaluator_train.mpirun", evaluator_dir(c) + "/config.yaml", extra};
  return run_on_ranks(c, launch, [&](Communicator& comm) {
    EvaluatorTrainJob job;
    job.motions_path = motions_of(c);
    job.output_dir = evaluator_dir(c);
    job.opts = c.evaluator_train;
    if (!args.get("resume").empty()) job.opts.resume = args.get("resume");
    for (std::string* p : {&job.opts.glove_vectors, &job.opts.glove_words})
      if (!p->empty()) *p = c.in_work_dir(*p);
    job.seed = c.run.seed;
    job.device = c.run.device;
    job.threads = c.run.threads;
    job.fingerprint = resume_fingerprint(c);
    job.config_yaml = dump_config(c);
    const EvaluatorTrainResult r = train_evaluator(job, comm);
    if (r.stopped_by_signal) {
      if (comm.is_root())
        spdlog::warn("evaluator-train: run the same command again to resume (exit code {})", kExitStopped);
      return kExitStopped;
    }
    if (comm.is_root()) {
      spdlog::info("evaluator-train: best step {}; real test motions R-Precision top-1/2/3 {:.3f} / {:.3f} / "
                   "{:.3f}, MM-Dist {:.3f} ({} motions, pools of 32) -> {}", r.best_step, r.test.top1, r.test.top2,
                   r.test.top3, r.test.mm_dist, r.test.items, job.output_dir);
      write_training_curves_png(job.output_dir + "/metrics.csv", job.output_dir + "/loss.png");
    }
    return kExitOk;
  });
}

}  // namespace

Stage make_evaluator_train_stage() {
  Stage s;
  s.name = "evaluator-train";
  s.summary = "train a text-motion evaluator on motions.h5 (for FID / R-Precision without a released one)";
  s.usage =
      "With evaluator_train.enabled: trains the T2M evaluator's networks (movement, motion and\n"
      "text encoders) on the train split's caption pairs, picks the best on val, and writes\n"
      "<work_dir>/<evaluator_train.output>/: evaluator.safetensors, mean.npy, std.npy,\n"
      "word_vectors.npy, words.txt (what evaluate.evaluator reads), report.json (real-motion\n"
      "R-Precision top-1/2/3 and MM-Dist on val and test), metrics.csv, loss.png, checkpoints/.\n"
      "Run it as `mpirun -np N motiongpt evaluator-train --config FILE`, or set\n"
      "evaluator_train.ranks. SIGTERM/SIGINT: checkpoint, exit 75; run again to resume.";
  s.in_pipeline = true;
  s.sections = {"evaluator_train"};
  s.excluded_keys = kNotInResult;
  s.flags = {{"resume", "auto | never | a checkpoint directory (default: evaluator_train.resume)", true, ""}};
  s.inputs = [](const Config& c) {
    std::vector<std::string> in;
    if (!c.evaluator_train.enabled) return in;
    in.push_back(motions_of(c));
    for (const std::string& p : {c.evaluator_train.glove_vectors, c.evaluator_train.glove_words})
      if (!p.empty()) in.push_back(c.in_work_dir(p));
    return in;
  };
  s.outputs = [](const Config& c) {
    return c.evaluator_train.enabled ? std::vector<std::string>{evaluator_files(evaluator_dir(c)).weights}
                                     : std::vector<std::string>{};
  };
  s.run = run_evaluator_train;
  return s;
}

Stage make_evaluator_import_command() {
  Stage s;
  s.name = "evaluator-import";
  s.summary = "check a converted T2M evaluator and install it as an evaluator folder for evaluate";
  s.writes_work_dir = true;
  s.usage =
      "Checks every tensor of --weights (names and shapes of the movement, motion and text\n"
      "encoders), --mean/--std (the evaluator's meta statistics, one value per feature) and\n"
      "--glove-vectors/--glove-words (one word per line, as many as vector rows), then copies\n"
      "them to --output (default <work_dir>/evaluator) with the names evaluate.evaluator\n"
      "reads: evaluator.safetensors, mean.npy, std.npy, word_vectors.npy, words.txt.";
  s.flags = {{"weights", "converted evaluator safetensors", true, ""},
             {"mean", "the evaluator's mean.npy", true, ""},
             {"std", "the evaluator's std.npy", true, ""},
             {"glove-vectors", "our_vab_data.npy (V, 300)", true, ""},
             {"glove-words", "V words, one per line", true, ""},
             {"output", "destination folder", true, ""}};
  s.run = [](const Config& c, const StageArgs& a) {
    EvaluatorFiles src;
    for (auto [flag, path] : {std::pair<const char*, std::string*>{"weights", &src.weights}, {"mean", &src.mean},
                              {"std", &src.std}, {"glove-vectors", &src.vectors}, {"glove-words", &src.words}}) {
      if (!a.has(flag)) throw bad_input(std::string("missing --") + flag + " FILE").field("evaluator-import");
      *path = a.get(flag);
    }
    const std::string out = a.has("output") ? a.get("output") : c.in_work_dir("evaluator");
    const int dim = c.data.source == "kit" ? 251 : 263;
    const int64_t tensors = import_evaluator(src, out, dim);
    spdlog::info("evaluator-import: {} tensors and the statistics and word vectors checked; installed in {} "
                 "(set evaluate.evaluator to it)", tensors, out);
    return kExitOk;
  };
  return s;
}

}  // namespace mg
