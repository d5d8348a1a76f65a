// The process runtime: the caching CPU allocator under libtorch, and the OpenMP
// wait-policy default of the executables (checked through libgomp's own report).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <thread>

#include "tests/common/test_env.h"
#include "trainer/runtime/cpu_caching_allocator.h"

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

// libgomp reads OMP_WAIT_POLICY when it is loaded; OMP_DISPLAY_ENV=VERBOSE makes it print
// the spin count it derived (0 for PASSIVE, 300000 when no policy was given, 3e10 for
// ACTIVE), so this checks that the launcher set the policy before libgomp started.
TEST(OmpDefaults, LauncherDefaultsToPassiveAndKeepsTheUsersChoice) {
  const std::string bin = motiongpt_bin();
  CommandResult d = run_command("env -u OMP_WAIT_POLICY OMP_DISPLAY_ENV=VERBOSE " + bin + " --help");
  EXPECT_EQ(d.exit_code, 0) << d.output;
  EXPECT_NE(d.output.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << d.output;
  CommandResult u = run_command("env OMP_WAIT_POLICY=ACTIVE OMP_DISPLAY_ENV=VERBOSE " + bin + " --help");
  EXPECT_NE(u.output.find("OMP_WAIT_POLICY = 'ACTIVE'"), std::string::npos) << u.output;
  EXPECT_EQ(u.output.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << u.output;
}

}  // namespace
}  // namespace mg::test
