// The process runtime: the caching CPU allocator under libtorch, the launcher's
// defaults: the OpenMP wait policy (checked through libgomp's own report) and flushed
// subnormal floats, and the build rule that our own at::parallel_for loops run in parallel.
#include <ATen/Parallel.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

#include "core/atomic_file.h"
#include "tests/common/test_env.h"
#include "trainer/runtime/cpu_caching_allocator.h"
#include "trainer/runtime/launch_defaults/flush_denormals.h"

namespace mg::test {
namespace {

TEST(CpuCachingAllocator, SizeClassesBoundTheSlack) {
  EXPECT_EQ(cpu_cache_size_class(1), 64u);
  EXPECT_EQ(cpu_cache_size_class(100), 128u);
  EXPECT_EQ(cpu_cache_size_class(64 * 1024), 64u * 1024);
  EXPECT_EQ(cpu_cache_size_class(64 * 1024 + 1), 72u * 1024);
  EXPECT_EQ(cpu_cache_size_class(1 << 20), 1u << 20);
  EXPECT_EQ(cpu_cache_size_class((1 << 20) + 1), (1u << 20) + (128u << 10));
  for (std::size_t n = 1000; n < (std::size_t(1) << 34); n = n * 7 / 3 + 11) {
    const std::size_t c = cpu_cache_size_class(n);
    EXPECT_GE(c, n);
    EXPECT_LE(double(c), double(n) * 1.125 + 64) << n;
    EXPECT_EQ(cpu_cache_size_class(c), c) << "a class is its own class";
  }
}

class CachingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(install_cpu_caching_allocator());
    cpu_cache_release();
  }
  void TearDown() override { set_cpu_cache_limit(uint64_t(1) << 32); }
};

TEST_F(CachingTest, FreedBlocksAreReused) {
  const CpuCacheStats s0 = cpu_cache_stats();
  void* first = nullptr;
  {
    torch::Tensor t = torch::full({1 << 20}, 3.0f);  // 4 MiB
    first = t.data_ptr();
  }
  EXPECT_EQ(cpu_cache_stats().cached_bytes, s0.cached_bytes + (4u << 20));
  torch::Tensor u = torch::empty({1 << 20});
  EXPECT_EQ(u.data_ptr(), first);
  EXPECT_EQ(cpu_cache_stats().hits, s0.hits + 1);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(u.data_ptr()) % 64, 0u) << "libtorch expects 64-byte alignment";
  u.fill_(2.0f);
  EXPECT_EQ((u * u).sum().item<float>(), 4.0f * float(1 << 20));
}

TEST_F(CachingTest, LimitBoundsTheFreeBytes) {
  set_cpu_cache_limit(9u << 20);
  for (int i = 0; i < 4; ++i) {
    torch::Tensor a = torch::empty({1 << 20}), b = torch::empty({1 << 20}), c = torch::empty({1 << 20});
  }
  EXPECT_LE(cpu_cache_stats().cached_bytes, 9u << 20);
  EXPECT_GT(cpu_cache_stats().cached_bytes, 0u);
  {
    torch::Tensor huge = torch::empty({5 << 20});  // 20 MiB: larger than the whole limit
  }
  EXPECT_LE(cpu_cache_stats().cached_bytes, 9u << 20);
  cpu_cache_release();
  EXPECT_EQ(cpu_cache_stats().cached_bytes, 0u);
}

TEST_F(CachingTest, ThreadsAllocateAndFreeConcurrently) {
  const uint64_t live0 = cpu_cache_stats().live_bytes;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([t] {
      for (int i = 0; i < 200; ++i) {
        torch::Tensor a = torch::full({20000 + 1000 * ((i + t) % 7)}, float(t));
        ASSERT_EQ(a.sum().item<float>(), float(t) * float(a.numel()));
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(cpu_cache_stats().live_bytes, live0) << "every block handed out came back";
}

// at::parallel_for's OpenMP loop is compiled where it is called: a target built without
// -fopenmp (mg_use_torch adds it) runs every chunk on the calling thread.
TEST(IntraOpParallelism, OurParallelForLoopsUseTheIntraOpThreads) {
  const int saved = at::get_num_threads();
  at::set_num_threads(2);
  std::mutex mu;
  std::set<std::thread::id> threads;
  int64_t covered = 0;
  at::parallel_for(0, 64, 1, [&](int64_t b, int64_t e) {
    std::lock_guard<std::mutex> lock(mu);
    threads.insert(std::this_thread::get_id());
    covered += e - b;
  });
  at::set_num_threads(saved);
  EXPECT_EQ(covered, 64);
  EXPECT_EQ(threads.size(), 2u);
}

// libgomp reads OMP_WAIT_POLICY when it is loaded; OMP_DISPLAY_ENV=VERBOSE makes it print
// the spin count it derived (0 for PASSIVE, 300000 when no policy was given, 3e10 for
// ACTIVE), so this checks what the launcher set before libgomp started, per verb: PASSIVE
// for work beside OpenBLAS, libgomp's own default for VQ-VAE training, the user's
// policy whenever one was given, and the project's own default replaced when inherited
// (a stage `pipeline run` started).
TEST(OmpDefaults, LauncherChoosesThePolicyByTheVerbAndKeepsTheUsersChoice) {
  const std::string bin = motiongpt_bin();
  auto spin_count = [&](const std::string& env, const std::string& verb) {
    CommandResult r = run_command("env -u OMP_WAIT_POLICY -u MG_OMP_WAIT_POLICY_DEFAULTED " + env +
                                  " OMP_DISPLAY_ENV=VERBOSE " + bin + " " + verb + " --help");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string key = "GOMP_SPINCOUNT = '";
    const size_t at = r.output.find(key);
    if (at == std::string::npos) return std::string("(no report) ") + r.output;
    return r.output.substr(at + key.size(), r.output.find('\'', at + key.size()) - at - key.size());
  };
  EXPECT_EQ(spin_count("", ""), "0");
  EXPECT_EQ(spin_count("", "finetune"), "0");
  EXPECT_EQ(spin_count("", "pipeline run"), "0");
  EXPECT_EQ(spin_count("", "vqvae-train"), "300000");
  EXPECT_EQ(spin_count("", "tokenize"), "0");
  EXPECT_EQ(spin_count("OMP_WAIT_POLICY=PASSIVE MG_OMP_WAIT_POLICY_DEFAULTED=1", "vqvae-train"), "300000");
  EXPECT_EQ(spin_count("MG_OMP_WAIT_POLICY_DEFAULTED=1", "finetune"), "0");
  EXPECT_EQ(spin_count("OMP_WAIT_POLICY=PASSIVE", "vqvae-train"), "0");
  EXPECT_EQ(spin_count("OMP_WAIT_POLICY=ACTIVE", "finetune"), "30000000000");
}

#if defined(__SSE__) || defined(__x86_64__)
// The calling thread's MXCSR as it was, restored when the test ends.
class SavedFloatControl : public ::testing::Test {
 protected:
  void SetUp() override { saved_ = _mm_getcsr(); }
  void TearDown() override {
    _mm_setcsr(saved_);
    unsetenv("MG_DENORMALS");
  }
  unsigned saved_ = 0;
};

// Arithmetic of a thread created after flush_denormals(), on plain floats and in a libtorch
// kernel: a product below FLT_MIN is 0 (flush to zero) and a subnormal operand reads as 0.
TEST_F(SavedFloatControl, FlushedInThreadsCreatedAfterwards) {
  ASSERT_EQ(flush_denormals(), DenormalsSetting::flushed);
  float product = -1, operand = -1, tensor = -1;
  bool flushed = false;
  std::thread([&] {
    flushed = denormals_flushed();
    volatile float tiny = 1e-30f, scale = 1e-10f, subnormal = 1e-40f, one = 1.0f;
    product = tiny * scale;
    operand = subnormal * one;
    tensor = (torch::full({4}, 1e-40f) * 1.0f).sum().item<float>();
  }).join();
  EXPECT_TRUE(flushed);
  EXPECT_EQ(product, 0.0f);
  EXPECT_EQ(operand, 0.0f);
  EXPECT_EQ(tensor, 0.0f);
}

// MG_DENORMALS=keep leaves IEEE gradual underflow: the same product is the subnormal 1e-40.
TEST_F(SavedFloatControl, KeptWhenTheUserAsks) {
  _mm_setcsr(saved_ & ~0x8040u);
  setenv("MG_DENORMALS", "keep", 1);
  EXPECT_EQ(flush_denormals(), DenormalsSetting::kept);
  EXPECT_FALSE(denormals_flushed());
  volatile float tiny = 1e-30f, scale = 1e-10f;
  const float product = tiny * scale;
  EXPECT_GT(product, 0.0f);
  EXPECT_LT(product, 1.2e-38f);
}

// A value that is neither choice changes nothing: the caller refuses it.
TEST_F(SavedFloatControl, AnotherValueIsRefusedAndChangesNothing) {
  _mm_setcsr(saved_ & ~0x8040u);
  setenv("MG_DENORMALS", "Keep", 1);
  EXPECT_EQ(flush_denormals(), DenormalsSetting::bad_value);
  EXPECT_FALSE(denormals_flushed());
  setenv("MG_DENORMALS", "flush", 1);
  EXPECT_EQ(flush_denormals(), DenormalsSetting::flushed);
}
#endif

// The launcher makes the setting before it loads the program; every stage's log says so.
TEST(FlushDenormals, EveryStageOfTheLauncherLogsIt) {
  TempDir dir;
  const std::string bin = motiongpt_bin();
  CommandResult flushed = run_command(bin + " prepare --set run.work_dir=" + (dir / "a"));
  ASSERT_EQ(flushed.exit_code, 0) << flushed.output;
  EXPECT_NE(read_file(dir / "a/logs/prepare.log").find("subnormal floats flushed to zero"), std::string::npos);
  CommandResult kept = run_command("env MG_DENORMALS=keep " + bin + " prepare --set run.work_dir=" + (dir / "b"));
  ASSERT_EQ(kept.exit_code, 0) << kept.output;
  EXPECT_EQ(read_file(dir / "b/logs/prepare.log").find("subnormal floats"), std::string::npos);
}

// A misspelt MG_DENORMALS stops the launcher before anything runs: exit 2, the variable
// named, no work dir written.
TEST(FlushDenormals, TheLauncherRefusesAnotherValue) {
  TempDir dir;
  CommandResult r = run_command("env MG_DENORMALS=off " + motiongpt_bin() + " prepare --set run.work_dir=" + (dir / "c"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("MG_DENORMALS: 'off' is not a choice"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "c"));
}

}  // namespace
}  // namespace mg::test
