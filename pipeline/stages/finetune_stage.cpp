// `motiongpt finetune`: the LoRA fine-tuning recipe (trainer/finetune/finetune.h), run
// data-parallel by every rank of an MPI job. Started without an MPI launcher and with
// finetune.ranks > 1 (e.g. by `pipeline run`), it re-executes itself under
// `mpirun -np ranks` with the resolved config and returns mpirun's exit code.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_digest_cache.h"
#include "core/log.h"
#include "core/work_dir_lock.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/distributed/communicator.h"
#include "trainer/finetune/finetune.h"

extern char** environ;

namespace mg {

namespace {

std::string model_dir_of(const Config& c) { return c.in_work_dir(c.model.dir); }
std::string output_dir_of(const Config& c) { return c.in_work_dir(c.finetune.output); }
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
      "finetune.allow_resume_mismatch"};
  return keys;
}

// What a checkpoint must have been trained with to be resumed: the result-deciding
// model, lora and finetune settings, the seed and the training data's hash.
std::string result_fingerprint(const Config& c, const std::string& instructions) {
  std::vector<std::string> excluded = finetune_excluded_keys();
  if (c.finetune.schedule != "cosine") excluded.push_back("finetune.steps");  // extending a constant schedule is fine
  std::string text = result_config_text(c, {"model", "lora", "finetune"}, excluded);
  text += "seed: " + std::to_string(c.run.seed) + "\n";
  if (std::filesystem::is_regular_file(instructions))
    text += "instructions_sha256: " + cached_sha256_file(instructions) + "\n";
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
  job.output_dir = output_dir_of(c);
  job.device = c.run.device;
  job.threads = c.run.threads;
  job.seed = c.run.seed;
  job.config_yaml = dump_config(c);
  job.fingerprint = result_fingerprint(c, job.instructions_path);
  return job;
}

pid_t g_child = 0;
void forward_signal(int sig) {
  if (g_child > 0) ::kill(g_child, sig);
}

// Runs `argv` and waits for it, passing SIGTERM/SIGINT on; returns its exit code.
int spawn_and_wait(const std::vector<std::string>& argv) {
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, cargv[0], nullptr, nullptr, cargv.data(), environ) != 0)
    throw bad_input("cannot start '" + argv[0] + "'").field("finetune.mpirun")
        .hint("install OpenMPI or set finetune.mpirun to the launcher's path");
  g_child = pid;
  std::signal(SIGTERM, forward_signal);
  std::signal(SIGINT, forward_signal);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  g_child = 0;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

int launch_under_mpirun(const Config& c, const StageArgs& args) {
  const std::string out = output_dir_of(c);
  make_dirs(out);
  const std::string config_file = out + "/config.yaml";
  write_file_atomically(config_file, dump_config(c));
  std::vector<std::string> argv = {c.finetune.mpirun, "--allow-run-as-root", "--oversubscribe",
                                   "-np", std::to_string(c.finetune.ranks)};
  // The ranks run under this process's work-dir lock; -x carries its token to ranks on
  // other hosts too.
  if (std::getenv(WorkDirLock::env_name())) argv.insert(argv.end(), {"-x", WorkDirLock::env_name()});
  argv.insert(argv.end(), {std::filesystem::read_symlink("/proc/self/exe").string(), "finetune", "--config",
                           config_file});
  if (!args.get("resume").empty()) argv.insert(argv.end(), {"--resume", args.get("resume")});
  if (args.has("allow-resume-mismatch")) argv.push_back("--allow-resume-mismatch");
  spdlog::info("finetune: launching {} ranks: {} -np {} ... --config {}", c.finetune.ranks,
               c.finetune.mpirun, c.finetune.ranks, config_file);
  return spawn_and_wait(argv);
}

int run_finetune_stage(const Config& c, const StageArgs& args) {
  if (!launched_by_mpi() && c.finetune.ranks > 1) return launch_under_mpirun(c, args);
  std::unique_ptr<Communicator> comm = make_communicator();
  init_logging(comm->size() > 1 ? comm->rank() : -1, c.run.log_level);
  if (comm->size() != c.finetune.ranks && comm->is_root())
    spdlog::info("finetune: the launcher started {} ranks (finetune.ranks {} applies only to "
                 "self-launch)", comm->size(), c.finetune.ranks);
  FinetuneResult r = run_finetune(make_job(c, args), *comm);
  if (r.stopped_by_signal && comm->is_root())
    spdlog::info("finetune: stopped by signal after step {}; resume with --resume auto", r.steps_done);
  return 0;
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
      "metrics.csv, checkpoints/step-NNNNNN/ (every finetune.checkpoint_every steps, at the\n"
      "end and on SIGTERM/SIGINT, then exit 0) and adapter/ (PEFT layout) when done.\n"
      "With --resume auto (the default) it continues bit-exactly from the newest valid\n"
      "checkpoint; a damaged one is skipped with a warning.";
  s.in_pipeline = true;
  s.sections = {"model", "lora", "finetune"};
  s.excluded_keys = finetune_excluded_keys();
  s.flags = {{"resume", "auto | never | a checkpoint directory (default: finetune.resume)", true, ""},
             {"allow-resume-mismatch", "resume even if the world size or the config differ", false, ""}};
  s.inputs = [](const Config& c) {
    return std::vector<std::string>{c.in_work_dir(c.finetune.instructions), model_dir_of(c)};
  };
  s.outputs = [](const Config& c) { return std::vector<std::string>{output_dir_of(c) + "/adapter"}; };
  s.run = run_finetune_stage;
  return s;
}

}  // namespace mg
