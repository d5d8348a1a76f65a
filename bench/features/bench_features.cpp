// bench_features [clips] [python_clips]: feature-extraction throughput (input frames/s)
// of the C++ extractor on one thread, against a NumPy re-implementation of the same
// algorithm (reference_extract.py) run on a subset in the same invocation. Clips are the
// released HumanML3D joints (fixtures) under random yaw, scale, translation, 2 mm noise
// and random windows of a forward-backward playback, so every clip is distinct.
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "dataprep/motion/features.h"
#include "dataprep/motion/quaternion.h"
#include "dataprep/npy/npy.h"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int J = 22;

struct Clip {
  int64_t frames;
  std::vector<double> joints;  // (frames, 22, 3)
};

std::vector<std::vector<float>> load_sources(std::vector<int64_t>* frames) {
  const char* env = std::getenv("MOTIONGPT_FIXTURES");
  std::string dir = env && *env ? env : MOTIONGPT_FIXTURES_DEFAULT;
  std::vector<std::vector<float>> out;
  for (const char* rel : {"/humanml3d/new_joints/012314.npy", "/humanml3d_early_2022/new_joints/000000.npy"}) {
    std::vector<int64_t> shape;
    out.push_back(mg::read_npy_f32(dir + rel, &shape));
    frames->push_back(shape.at(0));
  }
  return out;
}

std::vector<Clip> make_clips(int n, uint64_t seed) {
  std::vector<int64_t> src_frames;
  auto sources = load_sources(&src_frames);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.002);
  std::vector<Clip> clips(n);
  for (auto& c : clips) {
    // A window of 40..199 frames (the loaders' clip range) of the source played forward
    // then backward (ping-pong, 2T frames), so windows can be longer than the source.
    const int s = int(rng() % sources.size());
    const int64_t T = src_frames[s];
    const int64_t len = 40 + int64_t(rng() % 160);
    const int64_t start = int64_t(rng() % uint64_t(2 * T - len + 1));
    const mg::Quat<double> q = mg::qyaw(2 * M_PI * u(rng));
    const double scale = 0.9 + 0.2 * u(rng), tx = 4 * u(rng) - 2, tz = 4 * u(rng) - 2;
    c.frames = len;
    c.joints.resize(size_t(len * J * 3));
    for (int64_t t = 0; t < len; ++t) {
      const int64_t pp = start + t;
      const int64_t st = pp < T ? pp : 2 * T - 1 - pp;
      for (int j = 0; j < J; ++j) {
        const float* p = &sources[s][size_t((st * J + j) * 3)];
        mg::Vec3<double> v = mg::qrot(q, mg::Vec3<double>{p[0], p[1], p[2]});
        double* o = &c.joints[size_t((t * J + j) * 3)];
        o[0] = scale * v.x + tx + noise(rng);
        o[1] = scale * v.y + noise(rng);
        o[2] = scale * v.z + tz + noise(rng);
      }
    }
  }
  return clips;
}

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Extracts every clip once on this thread; returns wall seconds, *cpu the thread's CPU
// seconds (on a loaded machine the CPU time is the steadier figure).
double run_cpp(const std::vector<Clip>& clips, std::vector<std::vector<float>>* out, double* cpu) {
  mg::FeatureExtractor ex(mg::humanml3d_skeleton(), mg::humanml3d_target_offsets());
  out->resize(clips.size());
  for (size_t i = 0; i < clips.size(); ++i) (*out)[i].resize(size_t((clips[i].frames - 1) * 263));
  auto t0 = Clock::now();
  const double c0 = thread_cpu_seconds();
  for (size_t i = 0; i < clips.size(); ++i)
    ex.extract(clips[i].joints.data(), int64_t(clips[i].joints.size()), clips[i].frames,
               (*out)[i].data(), "bench");
  *cpu = thread_cpu_seconds() - c0;
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The first python3 on the list that imports numpy and scipy (MG_PYTHON overrides).
std::string find_python() {
  std::vector<std::string> candidates;
  if (const char* p = std::getenv("MG_PYTHON")) candidates.push_back(p);
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  for (const auto& c : candidates)
    if (std::system((c + " -c 'import numpy, scipy' >/dev/null 2>&1").c_str()) == 0) return c;
  return "";
}

struct Rate {
  double wall = 0, cpu = 0;  // frames per second of wall time / of CPU time
};

// Runs the NumPy baseline on clips [0, n); returns its frames/s (0 if unavailable) and
// the largest |C++ - NumPy| over all feature values.
Rate run_python(const std::vector<Clip>& clips, int n,
                const std::vector<std::vector<float>>& cpp, double* max_diff) {
  const std::string py = find_python();
  if (py.empty()) return {};
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("bench_features_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<double> all;
  std::vector<int64_t> lengths;
  for (int i = 0; i < n; ++i) {
    all.insert(all.end(), clips[i].joints.begin(), clips[i].joints.end());
    lengths.push_back(clips[i].frames);
  }
  const int64_t total = int64_t(all.size()) / (J * 3);
  mg::write_npy_f64((dir / "joints.npy").string(), all.data(), {total, J, 3});
  mg::write_npy_i64((dir / "lengths.npy").string(), lengths.data(), {int64_t(n)});
  std::string cmd = py + " " + BENCH_REFERENCE_SCRIPT + " " + (dir / "joints.npy").string() + " " +
                    (dir / "lengths.npy").string() + " " + (dir / "out.npy").string();
  FILE* p = ::popen(cmd.c_str(), "r");
  Rate r;
  if (p) {
    if (std::fscanf(p, "frames_per_s %lf %lf", &r.wall, &r.cpu) != 2) r = {};
    ::pclose(p);
  }
  *max_diff = 0;
  if (r.cpu > 0) {
    std::vector<float> ref = mg::read_npy_f32((dir / "out.npy").string());
    size_t k = 0;
    for (int i = 0; i < n; ++i)
      for (float v : cpp[i]) *max_diff = std::max(*max_diff, double(std::abs(v - ref[k++])));
  }
  fs::remove_all(dir);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 3000;
  const int n_py = std::min(n, argc > 2 ? std::atoi(argv[2]) : 100);
  if (n < 1) {
    std::fprintf(stderr, "usage: bench_features [clips >= 1] [numpy clips]\n");
    return 2;
  }
  std::vector<Clip> clips;
  try {
    clips = make_clips(n, 12314);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_features: %s (set MOTIONGPT_FIXTURES to the shared fixtures)\n",
                 e.what());
    return 2;
  }
  int64_t frames = 0;
  for (const auto& c : clips) frames += c.frames;
  std::vector<std::vector<float>> out;
  Rate cpp;
  for (int rep = 0; rep < 3; ++rep) {
    double cpu = 0, wall = run_cpp(clips, &out, &cpu);
    cpp.wall = std::max(cpp.wall, double(frames) / wall);
    cpp.cpu = std::max(cpp.cpu, double(frames) / cpu);
  }
  double max_diff = 0;
  const Rate py = n_py > 0 ? run_python(clips, n_py, out, &max_diff) : Rate{};
  std::printf("feature extraction, HumanML3D 22 joints -> 263-D, one thread\n");
  std::printf("%-28s %7s %16s %15s %12s\n", "implementation", "clips", "frames/s (wall)",
              "frames/s (cpu)", "ratio (cpu)");
  std::printf("%-28s %7d %16.0f %15.0f %12.1f\n", "C++ FeatureExtractor", n, cpp.wall, cpp.cpu,
              py.cpu > 0 ? cpp.cpu / py.cpu : 0.0);
  if (py.cpu > 0) {
    std::printf("%-28s %7d %16.0f %15.0f %12.1f\n", "NumPy reference (baseline)", n_py, py.wall,
                py.cpu, 1.0);
    std::printf("max |C++ - NumPy| over the baseline's %d clips: %.3g\n", n_py, max_diff);
  } else {
    std::printf("NumPy baseline not run (needs python3 with numpy and scipy; set MG_PYTHON)\n");
  }
  std::printf("%lld frames in %d clips (mean %.1f frames); C++ best of 3 runs\n",
              static_cast<long long>(frames), n, double(frames) / n);
  return 0;
}
