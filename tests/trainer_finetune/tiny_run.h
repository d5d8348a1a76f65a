#pragma once
// A tiny fine-tuning setup for tests and benchmarks: a random LLaMA in HF layout, a
// stand-in tokenizer file, an instructions.h5 of random prompt/response sequences made
// for that tokenizer, and a config YAML pointing at them. Plus process helpers to run
// the CLI (directly or under mpirun), watch it, and kill ranks.
#include <sys/types.h>

#include <map>
#include <string>
#include <cstdint>
#include <vector>

namespace mg::test {

struct TinySetup {
  std::string dir;            // everything lives under it
  std::string model_dir;      // config.json, model.safetensors, tokenizer.model
  std::string instructions;   // instructions.h5
};

struct TinyShape {
  int64_t hidden = 64, intermediate = 128, layers = 2, heads = 4, vocab = 96;
  int64_t train_examples = 64, val_examples = 16;
  int prompt_min = 4, prompt_max = 10, response_min = 4, response_max = 12;
};

// Writes the model and the data under `dir`.
TinySetup make_tiny_setup(const std::string& dir, const TinyShape& shape = {});
// Writes instructions.h5 at `path` for `tokenizer_sha256` (empty train split when
// train_examples == 0).
void write_tiny_instructions(const std::string& path, const std::string& tokenizer_sha256,
                             const TinyShape& shape, uint64_t seed);

// A config YAML for the setup; `finetune` holds extra lines of the finetune section
// ("  steps: 10\n"), `lora` of the lora section. Written to `path`.
void write_tiny_config(const std::string& path, const TinySetup& s, const std::string& output_dir,
                       const std::string& finetune, const std::string& lora = "");

// argv of `motiongpt finetune --config FILE extra...`, under mpirun when np > 1.
std::vector<std::string> finetune_argv(int np, const std::string& config,
                                       const std::vector<std::string>& extra = {});
// Joins argv into a shell command line (single-quoted).
std::string shell_line(const std::vector<std::string>& argv);

// Starts argv with stdout+stderr to `log`; returns the pid.
pid_t spawn_logged(const std::vector<std::string>& argv, const std::string& log);
// Waits up to timeout_s; returns the exit code (128+signal), or -1 on timeout.
int wait_for_exit(pid_t pid, double timeout_s);
// The processes whose parent is `pid`.
std::vector<pid_t> children_of(pid_t pid);
// The world rank of an OpenMPI rank process (from its environment), -1 if none.
int mpi_rank_of(pid_t pid);

// Last step in a metrics.csv (0 if it has no rows yet or is absent).
int64_t last_metrics_step(const std::string& metrics_csv);
// The columns step,loss,val_loss,lr,grad_norm of every row (the deterministic ones).
std::vector<std::string> deterministic_metrics(const std::string& metrics_csv);
// Every tensor of a safetensors file as float32 values.
std::map<std::string, std::vector<float>> read_f32_tensors(const std::string& path);

}  // namespace mg::test
