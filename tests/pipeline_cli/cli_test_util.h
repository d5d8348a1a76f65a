#pragma once
// Running the built `motiongpt` as a user does, from a scratch folder (a command that
// ends up on the embedded demo config writes runs/demo/ into its working directory).
#include <string>

#include "tests/common/test_env.h"

namespace mg::test {

// `cd DIR && ENV motiongpt ARGS`, stdout and stderr together.
CommandResult motiongpt_in(const std::string& dir, const std::string& args, const std::string& env = "");

// Writes DIR/NAME.yaml: work_dir DIR/NAME, a tiny synthetic dataset (prepare takes a
// second or two); `run` holds more lines of the run section ("  log_level: warn\n"),
// `sections` more sections. Returns the file's path.
std::string write_tiny_config(const std::string& dir, const std::string& name, const std::string& run = "",
                              const std::string& sections = "");

// Writes `path`: work_dir `work`, the whole pipeline up to finetune at the smallest sizes
// (framed synthetic clips, a 32-code VQ-VAE, a trained BPE tokenizer, a one-layer base
// made by base-lm, LoRA r 4); `tasks` is instruct.tasks ("t2m, init"), `finetune` the
// finetune section's flow mapping ("steps: 6, ranks: 1, ...").
void write_tiny_lm_config(const std::string& path, const std::string& work, const std::string& tasks,
                          const std::string& finetune);

// A tiny trained run: write_tiny_lm_config at `cfg` (work dir `work`, the four tasks, 8
// fine-tuning steps) with the sections `extra` appended, then `pipeline run --to
// generate`. Returns that command's result.
CommandResult make_tiny_trained_run(const std::string& cfg, const std::string& work, const std::string& extra);

// True when `text` has a line starting with a log timestamp "YYYY-MM-DD HH:MM:SS.mmm".
bool has_dated_log_line(const std::string& text);

}  // namespace mg::test
