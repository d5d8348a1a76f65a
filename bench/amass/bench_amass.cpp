// bench_amass [sequences] [seconds]: AMASS-style sequences (120 fps, np.savez, a body
// model of SMPL-H's size: 52 joints, 6864 vertices, 16 shape dims) to joint positions per
// second: the C++ path prepare runs (NpzArchive read, amass_joints; sequences spread over
// the threads) on 1 and 2 threads, against the NumPy reference of the tests on the same
// files in the same invocation; for all 52 joints and for the 22 body joints prepare
// keeps (both sides then stop the kinematic chain at joint 21). Both read the body model once, outside the timing, and
// every sequence file inside it. Prints the CPU with the figures.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/common/bench_util.h"
#include "core/parallel_for.h"
#include "dataprep/amass/amass_sequence.h"
#include "dataprep/amass/body_model.h"

namespace {

using Clock = std::chrono::steady_clock;
const std::string kPython = "/usr/bin/python3 ";

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  if (rc != 0) std::fprintf(stderr, "bench_amass: failed (%d): %s\n", rc, cmd.c_str());
  return rc;
}

// Best of `repeat` wall times of all sequences to joints on `threads` threads.
double cpp_seconds(const std::vector<std::string>& seqs, const mg::BodyModel& m, int joints, int threads,
                   int repeat, int64_t* frames) {
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    std::vector<int64_t> out(seqs.size());
    const auto t0 = Clock::now();
    mg::parallel_for(int64_t(seqs.size()), threads, [&](int64_t i) {
      thread_local mg::AmassSequence s;  // as prepare reads: one set of buffers a thread
      mg::read_amass_sequence(seqs[size_t(i)], s);
      mg::amass_joints(s, m, joints, 1, &out[size_t(i)]);
    });
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    *frames = 0;
    for (int64_t f : out) *frames += f;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 8;
  const int seconds = argc > 2 ? std::atoi(argv[2]) : 60;
  const char* env = std::getenv("MOTIONGPT_FIXTURES");
  const std::string fixtures = env && *env ? env : MOTIONGPT_FIXTURES_DEFAULT;
  const std::string dir = (std::filesystem::temp_directory_path() / "bench_amass").string();
  std::filesystem::create_directories(dir);
  const std::string ref = kPython + BENCH_REFERENCE_SCRIPT + " ";
  if (run(ref + "model " + fixtures + "/skeleton/000021_frame0_smplh52_joints.npy " + dir +
          "/model.npz --vertices-per-joint 132"))
    return 1;
  std::vector<std::string> seqs;
  std::string list;
  for (int i = 0; i < n; ++i) {
    seqs.push_back(dir + "/seq" + std::to_string(i) + ".npz");
    list += " " + seqs.back();
    if (run(ref + "sequence " + seqs.back() + " --frames " + std::to_string(120 * seconds) +
            " --fps 120 --seed " + std::to_string(i)))
      return 1;
  }
  const mg::BodyModel m = mg::load_body_model(dir + "/model.npz");
  int64_t frames = 0;
  cpp_seconds(seqs, m, 52, 2, 1, &frames);  // warm the page cache for both sides
  std::printf("CPU: %s\n", mg::bench::cpu_name().c_str());
  std::printf("%d sequences x %d s at 120 fps (np.savez, %.1f MB each) -> %lld frames at 20 fps\n", n, seconds,
              double(std::filesystem::file_size(seqs[0])) / 1e6, (long long)frames);
  std::printf("| joints | path | seconds | frames/s | vs NumPy |\n|---|---|---|---|---|\n");
  for (int joints : {52, 22}) {
    const double c1 = cpp_seconds(seqs, m, joints, 1, 3, &frames);
    const double c2 = cpp_seconds(seqs, m, joints, 2, 3, &frames);
    const std::string out = dir + "/numpy_seconds.txt";
    if (run(ref + "bench " + dir + "/model.npz" + list + " --joints " + std::to_string(joints) +
            " --repeat 3 > " + out))
      return 1;
    double py = 0;
    std::ifstream(out) >> py;
    std::printf("| %d | NumPy reference (1 process) | %.4f | %.0f | 1.00x |\n", joints, py, double(frames) / py);
    std::printf("| %d | C++, 1 thread | %.4f | %.0f | %.1fx |\n", joints, c1, double(frames) / c1, py / c1);
    std::printf("| %d | C++, 2 threads | %.4f | %.0f | %.1fx |\n", joints, c2, double(frames) / c2, py / c2);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
