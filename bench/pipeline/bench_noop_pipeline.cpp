// bench_noop_pipeline [--baseline BIN] [--dir DIR] [--clips-per-family N] [--runs K]
// The time of a `pipeline run` with nothing to do, over a HumanML3D-size synthetic
// dataset (default 2923 clips per family, 29230 clips, motions.h5 of several GB), up to
// tokenize: prepare, vqvae-train (a tiny model, 2 steps) and tokenize, whose stamps
// name motions.h5 and the VQ-VAE weights as inputs. Each binary gets its own work dir
// under DIR, set up by one real run (reused when DIR is given again), then the no-op run
// is timed K times. --baseline runs another motiongpt (an older build) the same way in
// the same invocation; the table gives the ratio.
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/common/bench_util.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Result {
  int exit_code = -1;
  std::string output;
  double seconds = 0;
};

Result run(const std::string& cmd) {
  Result r;
  const auto t0 = Clock::now();
  FILE* p = ::popen(("(" + cmd + ") 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string config_text(int per_family) {
  std::ostringstream y;
  y << "run:\n  seed: 1\n"
    << "data:\n  source: synthetic\n  synthetic:\n    clips_per_family: " << per_family << "\n"
    << "vqvae:\n  model:\n    nb_code: 64\n    code_dim: 32\n    width: 32\n    depth: 1\n"
    << "  train:\n    steps: 2\n    batch: 8\n    window: 32\n    log_every: 1\n    val_every: 0\n"
    << "    checkpoint_every: 2\n";
  return y.str();
}

struct Timing {
  std::string label;
  double setup_s = 0;
  std::vector<double> noop_s;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

bool measure(const std::string& label, const std::string& bin, const std::string& cfg, const std::string& work,
             int runs, Timing& t) {
  t.label = label;
  const std::string cmd = bin + " pipeline run " + cfg + " --to tokenize --set run.work_dir=" + work;
  std::fprintf(stderr, "%s: setting up %s ...\n", label.c_str(), work.c_str());
  Result setup = run(cmd);
  if (setup.exit_code != 0) {
    std::fprintf(stderr, "%s: the setup run failed (exit %d):\n%s\n", label.c_str(), setup.exit_code,
                 setup.output.c_str());
    return false;
  }
  t.setup_s = setup.seconds;
  for (int i = 0; i < runs; ++i) {
    Result r = run(cmd);
    if (r.exit_code != 0 || r.output.find("everything is up to date") == std::string::npos) {
      std::fprintf(stderr, "%s: run %d was not a no-op (exit %d):\n%s\n", label.c_str(), i + 1, r.exit_code,
                   r.output.c_str());
      return false;
    }
    t.noop_s.push_back(r.seconds);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string baseline, dir = (std::filesystem::temp_directory_path() / "bench_noop_pipeline").string();
  int per_family = 2923, runs = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--baseline") baseline = value;
    else if (flag == "--dir") dir = value;
    else if (flag == "--clips-per-family") per_family = std::atoi(value.c_str());
    else if (flag == "--runs") runs = std::max(1, std::atoi(value.c_str()));
    else {
      std::fprintf(stderr, "usage: bench_noop_pipeline [--baseline BIN] [--dir DIR] [--clips-per-family N] [--runs K]\n");
      return 2;
    }
  }
  std::filesystem::create_directories(dir);
  const std::string cfg = dir + "/bench.yaml";
  std::ofstream(cfg) << config_text(per_family);

  std::vector<Timing> timings;
  if (!baseline.empty()) {
    timings.emplace_back();
    if (!measure("baseline", baseline, cfg, dir + "/baseline", runs, timings.back())) return 1;
  }
  timings.emplace_back();
  if (!measure("this build", MG_MOTIONGPT_BIN, cfg, dir + "/current", runs, timings.back())) return 1;

  std::printf("no-op `pipeline run --to tokenize`, %d clips per family (%d clips), %d runs each, on %s\n",
              per_family, per_family * 10, runs, mg::bench::cpu_name().c_str());
  std::printf("%-12s %10s %12s %12s %8s\n", "binary", "setup s", "first no-op", "median no-op", "ratio");
  const double base = median(timings.front().noop_s);
  for (const Timing& t : timings)
    std::printf("%-12s %10.1f %12.2f %12.2f %8.2f\n", t.label.c_str(), t.setup_s, t.noop_s.front(),
                median(t.noop_s), median(t.noop_s) / base);
  std::printf("target: median no-op under 3 s\n");
  return 0;
}
