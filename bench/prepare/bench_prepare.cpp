// bench_prepare [clips_per_family] [out_dir] [baseline_fraction]
// End-to-end `prepare` of the synthetic source (default 2923 clips per family, 10
// families = 29230 clips, HumanML3D size) with data.threads = 2, its phases (generate,
// extract, write) and extraction rate, against baselines run in the same invocation:
// the same prepare on one thread over a fraction of the clips (rate per thread), and a
// plain fwrite+fsync of the feature bytes (what the HDF5 write costs over raw I/O).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/log.h"
#include "dataprep/prepare/prepare.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU seconds of this process (all threads): on a shared, loaded machine wall time
// mostly measures the other tenants; CPU time says what the work itself costs.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Run {
  mg::PrepareReport report;
  double total_s = 0, cpu_s = 0;
};

Run run(int per_family, int threads, const std::string& out) {
  mg::PrepareOptions o;
  o.source = "synthetic";
  o.synthetic.clips_per_family = per_family;
  o.threads = threads;
  auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  Run r{mg::run_prepare(o, out), 0, 0};
  r.total_s = since(t0);
  r.cpu_s = cpu_seconds() - c0;
  return r;
}

// fwrite + fsync of `bytes` zero bytes: the raw I/O floor for the write phase.
double raw_write_seconds(const std::string& path, int64_t bytes) {
  std::vector<char> buf(size_t(1) << 24, 1);
  auto t0 = Clock::now();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return -1;
  for (int64_t left = bytes; left > 0; left -= int64_t(buf.size()))
    std::fwrite(buf.data(), 1, size_t(std::min<int64_t>(left, int64_t(buf.size()))), f);
  std::fflush(f);
  fsync(fileno(f));
  std::fclose(f);
  double s = since(t0);
  std::filesystem::remove(path);
  return s;
}

double rate(const mg::PrepareReport& r) { return r.extract_seconds > 0 ? r.extracted_frames / r.extract_seconds : 0; }

}  // namespace

int main(int argc, char** argv) {
  const int per_family = argc > 1 ? std::atoi(argv[1]) : 2923;
  const std::string dir = argc > 2 ? argv[2] : std::filesystem::temp_directory_path().string();
  const double fraction = argc > 3 ? std::atof(argv[3]) : 0.1;
  mg::init_logging(-1, "warn");
  const std::string out = dir + "/bench_prepare_motions.h5";
  try {
    const int base_per_family = std::max(1, int(per_family * fraction));
    Run base = run(base_per_family, 1, out);
    Run full = run(per_family, 2, out);
    const int64_t bytes = full.report.frames * 263 * 4;
    const double raw = raw_write_seconds(dir + "/bench_prepare_raw.bin", bytes);
    std::filesystem::remove(out);
    std::printf("prepare, synthetic source: %lld clips written (%lld skipped), %lld feature rows, %.2f GB\n",
                (long long)full.report.clips, (long long)full.report.skipped,
                (long long)full.report.frames, bytes / 1e9);
    std::printf("%-44s %10s %14s %8s\n", "run", "seconds", "frames/s", "ratio");
    std::printf("%-44s %10.2f %14.0f %8.2f\n", "baseline: extract, 1 thread, subset", base.report.extract_seconds,
                rate(base.report), 1.0);
    std::printf("%-44s %10.2f %14.0f %8.2f\n", "extract, 2 threads, full", full.report.extract_seconds,
                rate(full.report), rate(full.report) / rate(base.report));
    std::printf("%-44s %10.2f %14s %8.2f\n", "baseline: raw fwrite+fsync of the features", raw, "-", 1.0);
    std::printf("%-44s %10.2f %14s %8.2f\n", "write motions.h5 (HDF5, atomic)", full.report.write_seconds, "-",
                full.report.write_seconds / raw);
    std::printf("%-44s %10.2f\n", "generate + plan", full.report.read_seconds);
    std::printf("%-44s %10.2f\n", "other (assemble, statistics, hashes)",
                full.total_s - full.report.read_seconds - full.report.extract_seconds -
                    full.report.write_seconds);
    std::printf("%-44s %10.2f   (target < 60 s)\n", "end-to-end prepare, 2 threads", full.total_s);
    std::printf("%-44s %10.2f   (both threads; wall/cpu = %.2f)\n", "  of which CPU seconds", full.cpu_s,
                full.total_s / full.cpu_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_prepare: %s\n", e.what());
    return 1;
  }
  return 0;
}
