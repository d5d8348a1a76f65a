// `motiongpt finetune`: the LoRA fine-tuning recipe (trainer/finetune/finetune.h), run
// data-parallel by every rank of an MPI job. Started without an MPI launcher and with
// finetune.ranks > 1 (e.g. by `pipeline run`), it re-executes itself under
// `mpirun -np ranks` with the resolved config and returns mpirun's exit code.
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_digest_cache.h"
#include "core/input_hash.h"
#include "core/log.h"
#include "dataprep/instruct/answer_layout.h"
#include "pipeline/stages/finetune_check.h"
#include "pipeline/stages/mpi_launch.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/distributed/communicator.h"
#include "trainer/finetune/finetune.h"
#include "trainer/training/training_curves.h"


namespace mg {

namespace {

std::string model_dir_of(const Config& c) { return c.in_work_dir(c.model.dir); }
std::string finetune_dir(const Config& c) { return c.in_work_dir(c.finetune.output); }
std::string tokenizer_of(const Config& c) {
  return c.model.tokenizer.empty() ? model_dir_of(c) + "/tokenizer.model" : c.in_work_dir(c.model.tokenizer);
}

// The finetune options that cannot change the trained weights: where they are written,
// how often the run logs, validates or saves, how it resumes and how it is launched.
const std::vector<std::string>& finetune_excluded_keys() {
  static const std::vector<std::string> keys = {
      "finetune.output",    "finetune.ranks",       "finetune.mpirun",
      "finetune.val_every", "finetune.val_examples", "finetune.log_every",
      "finetune.checkpoint_every", "finetune.keep_last", "finetune.resume",
      "finetune.allow_resume_mismatch", "finetune.eval_every", "finetune.eval_items", "finetune.best_metric"};
  return keys;
}

// What a checkpoint must have been trained with to be resumed: the result-deciding
// model, lora and finetune settings, the seed, the training data's hash and the base
// model folder's listing (a re-made base of the same shapes must not resume the adapter
// of the old one).
std::string result_fingerprint(const Config& c, const std::string& instructions) {
  std::vector<std::string> excluded = finetune_excluded_keys();
  if (c.finetune.schedule != "cosine") excluded.push_back("finetune.steps");  // a constant schedule may be extended
  std::string text = result_config_text(c, {"model", "lora", "finetune"}, excluded);
  text += "run.seed: " + std::to_string(c.run.seed) + "\n";
  if (std::filesystem::is_regular_file(instructions))
    text += "instructions_sha256: " + cached_sha256_file(instructions) + "\n";
  text += "base_model: " + hash_input_path(model_dir_of(c)) + "\n";
  return text;
}

FinetuneJob make_job(const Config& c, const StageArgs& args) {
  FinetuneJob job;
  job.model = c.model;
  job.lora = c.lora;
  job.options = c.finetune;
  if (!args.get("resume").empty()) job.options.resume = args.get("resume");
  if (args.has("allow-resume-mismatch")) job.options.allow_resume_mismatch = true;
  job.model_dir = model_dir_of(c);
  job.tokenizer_path = tokenizer_of(c);
  job.instructions_path = c.in_work_dir(c.finetune.instructions);
  job.output_dir = finetune_dir(c);
  job.device = c.run.device;
  job.threads = c.run.threads;
  job.seed = c.run.seed;
  job.clean_run_keys = AnswerLayouts(c.instruct).of(TaskKind::Key) == AnswerLayout::KeysThenMotion;
  job.config_yaml = dump_config(c);
  job.fingerprint = result_fingerprint(c, job.instructions_path);
  job.check = make_generation_check(c);
  return job;
}

int run_finetune_stage(const Config& c, const StageArgs& args) {
  std::vector<std::string> extra;
  if (!args.get("resume").empty()) extra.insert(extra.end(), {"--resume", args.get("resume")});
  if (args.has("allow-resume-mismatch")) extra.push_back("--allow-resume-mismatch");
  const RankLaunch launch{"finetune", c.finetune.ranks, c.finetune.mpirun, "finetune.mpirun",
                          finetune_dir(c) + "/config.yaml", extra};
  return run_on_ranks(c, launch, [&](Communicator& comm) {
    if (comm.size() != c.finetune.ranks && comm.is_root())
      spdlog::info("finetune: the launcher started {} ranks (finetune.ranks {} applies only to "
                   "self-launch)", comm.size(), c.finetune.ranks);
    FinetuneResult r = run_finetune(make_job(c, args), comm);
    if (!r.stopped_by_signal) {
      if (comm.is_root()) write_training_curves_png(finetune_dir(c) + "/metrics.csv", finetune_dir(c) + "/loss.png");
      return kExitOk;
    }
    if (comm.is_root())
      spdlog::warn("finetune: stopped by a signal after step {}, checkpoint saved; run the same command "
                   "again to resume (exit code {})", r.steps_done, kExitStopped);
    return kExitStopped;
  });
}

}  // namespace

Stage make_finetune_stage() {
  Stage s;
  s.name = "finetune";
  s.summary = "instructions.h5 + base LLaMA -> LoRA adapter (data-parallel, resumable)";
  s.usage =
      "Trains LoRA adapters on finetune.instructions with the frozen model.dir. Run it as\n"
      "`mpirun -np N motiongpt finetune --config FILE` (one rank per device), or set\n"
      "finetune.ranks and it launches mpirun itself. Writes <finetune.output>/: config.yaml,\n"
      "metrics.csv, loss.png (its curves), checkpoints/step-NNNNNN/ (every finetune.checkpoint_every steps, at the\n"
      "end and on SIGTERM/SIGINT, then exit 75: run again to resume) and adapter/ (PEFT\n"
      "layout) when done.\n"
      "With --resume auto (the default) it continues bit-exactly from the newest valid\n"
      "checkpoint; a damaged one is skipped with a warning.";
  s.in_pipeline = true;
  s.sections = {"model", "lora", "finetune"};
  s.excluded_keys = finetune_excluded_keys();
  s.flags = {{"resume", "auto | never | a checkpoint directory (default: finetune.resume)", true, ""},
             {"allow-resume-mismatch", "resume even if the world size or the config differ", false, ""}};
  s.inputs = [](const Config& c) {
    std::vector<std::string> in = {c.in_work_dir(c.finetune.instructions), model_dir_of(c)};
    for (const auto& p : generation_check_inputs(c)) in.push_back(p);
    return in;
  };
  s.outputs = [](const Config& c) { return std::vector<std::string>{finetune_dir(c) + "/adapter"}; };
  s.run = run_finetune_stage;
  return s;
}

}  // namespace mg
