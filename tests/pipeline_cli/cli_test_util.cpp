#include "tests/pipeline_cli/cli_test_util.h"

#include <regex>
#include <sstream>

#include "core/atomic_file.h"

namespace mg::test {

CommandResult motiongpt_in(const std::string& dir, const std::string& args, const std::string& env) {
  return run_command("cd '" + dir + "' && " + env + (env.empty() ? "" : " ") + motiongpt_bin() + " " + args);
}

std::string write_tiny_config(const std::string& dir, const std::string& name, const std::string& run,
                              const std::string& sections) {
  const std::string path = dir + "/" + name + ".yaml";
  write_file_atomically(path, "run:\n  work_dir: " + dir + "/" + name + "\n" + run +
                                  "data:\n  source: synthetic\n  synthetic:\n    clips_per_family: 2\n" + sections);
  return path;
}

void write_tiny_lm_config(const std::string& path, const std::string& work, const std::string& tasks,
                          const std::string& finetune) {
  write_file_atomically(path,
      "run: {name: t, work_dir: " + work + ", seed: 3, threads: 1}\n"
      "data: {source: synthetic, synthetic: {clips_per_family: 6, framing: 0.75}}\n"
      "vqvae:\n"
      "  model: {nb_code: 32, code_dim: 16, width: 16, depth: 1}\n"
      "  train: {steps: 30, batch: 8, window: 32, warmup_steps: 5, milestones: [20], log_every: 10,"
      " val_every: 0, checkpoint_every: 100}\n"
      "instruct: {train_tokenizer: true, tokenizer_vocab_size: 400, tokenizer_code_pieces: true,"
      " tasks: [" + tasks + "]}\n"
      "base_lm: {create: true, hidden_size: 32, intermediate_size: 64, layers: 1, heads: 2, kv_heads: 1}\n"
      "model: {dir: base_lm}\n"
      "lora: {rank: 4, alpha: 8}\n"
      "finetune: {" + finetune + "}\n");
}

CommandResult make_tiny_trained_run(const std::string& cfg, const std::string& work, const std::string& extra) {
  write_tiny_lm_config(cfg, work, "t2m, init, last, key",
                       "steps: 8, global_batch: 4, micro_batch: 2, warmup_steps: 2, val_every: 0, log_every: 4");
  write_file_atomically(cfg, read_file(cfg) + extra);
  return run_command(motiongpt_bin() + " pipeline run " + cfg + " --to generate 2>&1");
}

bool has_dated_log_line(const std::string& text) {
  static const std::regex dated(R"(^\d{4}-\d{2}-\d{2} \d{2}:\d{2}:\d{2}\.\d{3} [TDIWE] )");
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (std::regex_search(line, dated)) return true;
  return false;
}

}  // namespace mg::test
