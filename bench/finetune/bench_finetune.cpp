// Data-parallel scaling of LoRA fine-tuning, on the LLaMA issue's benchmark config
// (hidden 512, 8 layers, 32k vocab, sequences of 256 tokens, micro-batch 4, LoRA r 64 on
// q_proj and v_proj, fp32 on CPU). Both runs train the same global batch of 8 per step:
//   baseline   1 rank  x 1 thread, 2 micro-batches per step
//   candidate  2 ranks x 1 thread, 1 micro-batch per rank per step (mpirun -np 2)
// It reads each run's metrics.csv and reports the median over the timed steps (the
// first is warm-up) of tokens/s, step time and allreduce time; scaling = tokens/s ratio
// (target >= 1.85x), allreduce share = allreduce time / step time.
//   bench_finetune [steps=4] [scratch dir]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/sha256.h"
#include "dataprep/h5/instructions_file.h"
#include "trainer/llama/llama_model.h"

namespace fs = std::filesystem;

namespace {

void write_data(const std::string& path, const std::string& tokenizer_sha, int64_t vocab) {
  std::mt19937_64 rng(3);
  mg::InstructionsFile f;
  f.tokenizer_sha256 = tokenizer_sha;
  f.vocab_size = int(vocab);
  for (auto [name, n] : {std::pair<std::string, int>{"train", 256}, {"val", 8}}) {
    mg::InstructionSplit s;
    s.offsets.push_back(0);
    for (int i = 0; i < n; ++i) {  // 256 tokens: BOS, 63 prompt, 191 answer, EOS
      s.tokens.push_back(1);
      for (int t = 0; t < 254; ++t) s.tokens.push_back(int32_t(3 + rng() % uint64_t(vocab - 3)));
      s.tokens.push_back(2);
      s.prompt_len.push_back(64);
      s.offsets.push_back(int64_t(s.tokens.size()));
      s.task.push_back(0);
      s.motion.push_back(i);
      s.caption.push_back(i);
    }
    f.splits[name] = std::move(s);
  }
  mg::write_instructions(path, f);
}

struct Timing { double tokens_per_s = 0, step_s = 0, allreduce_s = 0; };

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Medians over the rows after the first (warm-up).
Timing read_timing(const std::string& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<double> tps, step, ar;
  for (int row = 0; std::getline(in, line); ++row) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    if (row == 0 || c.size() < 9) continue;
    tps.push_back(std::stod(c[5]));
    step.push_back(std::stod(c[7]));
    ar.push_back(std::stod(c[8]));
  }
  return {median(tps), median(step), median(ar)};
}

Timing run(const std::string& dir, int ranks, int steps) {
  const std::string cfg = dir + "/bench.yaml", out = dir + "/run_np" + std::to_string(ranks);
  fs::remove_all(out);
  std::ostringstream y;
  y << "run:\n  work_dir: " << dir << "\n  threads: 1\n  log_level: warn\n"
    << "model:\n  dir: " << dir << "/model\n"
    << "lora:\n  rank: 64\n  alpha: 16\n  dropout: 0.05\n  targets: [q_proj, v_proj]\n"
    << "finetune:\n  instructions: " << dir << "/instructions.h5\n  output: " << out
    << "\n  steps: " << steps << "\n  global_batch: 8\n  micro_batch: 4\n  max_seq_len: 256\n"
    << "  warmup_steps: 2\n  val_every: 0\n  checkpoint_every: 0\n";
  mg::write_file_atomically(cfg, y.str());
  std::string cmd = std::string(ranks > 1 ? MPIEXEC " --allow-run-as-root --oversubscribe --bind-to none -np 2 " : "") +
                    "env OMP_NUM_THREADS=1 " MOTIONGPT_BIN " finetune --config " + cfg;
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "bench_finetune: run failed: %s\n", cmd.c_str());
    std::exit(1);
  }
  return read_timing(out + "/metrics.csv");
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 4;
  const std::string dir = argc > 2 ? argv[2] : (fs::temp_directory_path() / "motiongpt-bench-finetune").string();
  if (!fs::exists(dir + "/instructions.h5")) {
    mg::LlamaConfig c;
    c.hidden_size = 512;
    c.intermediate_size = 1376;
    c.num_hidden_layers = 8;
    c.num_attention_heads = 8;
    c.num_key_value_heads = 8;
    c.head_dim = 64;
    c.vocab_size = 32000;
    c.max_position_embeddings = 512;
    mg::make_dirs(dir + "/model");
    mg::write_random_llama(dir + "/model", c, 1, mg::DType::F32);
    mg::write_file_atomically(dir + "/model/tokenizer.model", "benchmark stand-in tokenizer\n");
    write_data(dir + "/instructions.h5", mg::sha256_file(dir + "/model/tokenizer.model"), c.vocab_size);
  }
  const Timing one = run(dir, 1, steps), two = run(dir, 2, steps);
  std::printf("\nLoRA fine-tuning, d512 x 8 layers, 32k vocab, seq 256, micro 4, r 64 (q,v), "
              "global batch 8, median of %d steps\n", steps - 1);
  std::printf("%-22s %12s %10s %12s %10s %14s\n", "config", "tokens/s", "step s", "allreduce s",
              "scaling", "allreduce %");
  for (auto [name, t] : {std::pair<const char*, Timing>{"1 rank x 1 thread", one}, {"2 ranks x 1 thread", two}})
    std::printf("%-22s %12.1f %10.3f %12.5f %9.2fx %13.2f%%\n", name, t.tokens_per_s, t.step_s,
                t.allreduce_s, t.tokens_per_s / one.tokens_per_s, 100.0 * t.allreduce_s / t.step_s);
  std::printf("scaling target >= 1.85x: %s\n", two.tokens_per_s / one.tokens_per_s >= 1.85 ? "met" : "NOT met");
  return 0;
}
