#include "tests/trainer_finetune/tiny_run.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/sha256.h"
#include "dataprep/h5/instructions_file.h"
#include "tests/common/test_env.h"
#include "trainer/llama/llama_model.h"

extern char** environ;

namespace mg::test {

namespace fs = std::filesystem;

void write_tiny_instructions(const std::string& path, const std::string& tokenizer_sha256,
                             const TinyShape& shape, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](int lo, int hi) { return lo + int(rng() % uint64_t(hi - lo + 1)); };
  InstructionsFile f;
  f.tokenizer_sha256 = tokenizer_sha256;
  f.vocab_size = int(shape.vocab);
  f.max_seq_len = 512;
  for (auto [name, n] : {std::pair<std::string, int64_t>{"train", shape.train_examples},
                         {"val", shape.val_examples}}) {
    InstructionSplit s;
    s.offsets.push_back(0);
    for (int64_t i = 0; i < n; ++i) {
      const int p = uniform(shape.prompt_min, shape.prompt_max);
      const int r = uniform(shape.response_min, shape.response_max);
      s.tokens.push_back(f.bos_id);
      for (int t = 0; t < p + r; ++t) s.tokens.push_back(uniform(3, int(shape.vocab) - 1));
      s.tokens.push_back(f.eos_id);
      s.prompt_len.push_back(1 + p);
      s.offsets.push_back(int64_t(s.tokens.size()));
      s.task.push_back(uint8_t(i % 4));
      s.motion.push_back(int32_t(i));
      s.caption.push_back(int32_t(i));
    }
    f.splits[name] = std::move(s);
  }
  write_instructions(path, f);
}

TinySetup make_tiny_setup(const std::string& dir, const TinyShape& shape) {
  TinySetup s;
  s.dir = dir;
  s.model_dir = dir + "/model";
  s.instructions = dir + "/instructions.h5";
  make_dirs(s.model_dir);
  LlamaConfig c;
  c.hidden_size = shape.hidden;
  c.intermediate_size = shape.intermediate;
  c.num_hidden_layers = shape.layers;
  c.num_attention_heads = shape.heads;
  c.num_key_value_heads = shape.heads;
  c.head_dim = shape.hidden / shape.heads;
  c.vocab_size = shape.vocab;
  c.max_position_embeddings = 512;
  write_random_llama(s.model_dir, c, 11, DType::F32);
  // Finetune only hashes the tokenizer (to match it with the data), so any bytes do.
  write_file_atomically(s.model_dir + "/tokenizer.model", "stand-in tokenizer for tests\n");
  write_tiny_instructions(s.instructions, sha256_file(s.model_dir + "/tokenizer.model"), shape, 5);
  return s;
}

void write_tiny_config(const std::string& path, const TinySetup& s, const std::string& output_dir,
                       const std::string& finetune, const std::string& lora) {
  std::ostringstream y;
  y << "run:\n  work_dir: " << s.dir << "\n  seed: 7\n  threads: 1\n  log_level: info\n"
    << "model:\n  dir: " << s.model_dir << "\n"
    << "lora:\n  rank: 4\n  alpha: 8\n" << (lora.empty() ? "  dropout: 0.1\n" : lora)
    << "finetune:\n  instructions: " << s.instructions << "\n  output: " << output_dir << "\n"
    << finetune;
  write_file_atomically(path, y.str());
}

std::vector<std::string> finetune_argv(int np, const std::string& config,
                                       const std::vector<std::string>& extra) {
  std::vector<std::string> argv;
  if (np > 1) argv = {"mpirun", "--allow-run-as-root", "--oversubscribe", "-np", std::to_string(np)};
  for (const auto& a : {motiongpt_bin(), std::string("finetune"), std::string("--config"), config})
    argv.push_back(a);
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) line += (line.empty() ? "'" : " '") + a + "'";
  return line;
}

pid_t spawn_logged(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  pid_t pid = -1;
  int rc = posix_spawnp(&pid, cargv[0], &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int wait_for_exit(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      return 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return -1;
}

std::vector<pid_t> children_of(pid_t pid) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so parse after the last ')'.
    std::istringstream rest(line.substr(line.rfind(')') + 2));
    std::string state;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == pid) out.push_back(pid_t(std::stol(name)));
  }
  return out;
}

int mpi_rank_of(pid_t pid) {
  std::ifstream env("/proc/" + std::to_string(pid) + "/environ");
  std::string var;
  while (std::getline(env, var, '\0'))
    if (var.rfind("OMPI_COMM_WORLD_RANK=", 0) == 0) return std::stoi(var.substr(21));
  return -1;
}

int64_t last_metrics_step(const std::string& metrics_csv) {
  std::ifstream in(metrics_csv);
  std::string line, last;
  std::getline(in, line);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (last.empty()) return 0;
  return std::stoll(last.substr(0, last.find(',')));
}

std::vector<std::string> deterministic_metrics(const std::string& metrics_csv) {
  std::ifstream in(metrics_csv);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    size_t cut = 0;
    for (int commas = 0; commas < 5 && cut != std::string::npos; ++commas) cut = line.find(',', cut + 1);
    rows.push_back(line.substr(0, cut));
  }
  return rows;
}

std::map<std::string, std::vector<float>> read_f32_tensors(const std::string& path) {
  auto f = SafetensorsFile::open(path);
  std::map<std::string, std::vector<float>> out;
  for (const auto& t : f->tensors()) {
    std::vector<float> v(size_t(t.numel()));
    std::memcpy(v.data(), t.data, v.size() * sizeof(float));
    out[t.name] = std::move(v);
  }
  return out;
}

}  // namespace mg::test
