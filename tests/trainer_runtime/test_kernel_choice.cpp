// use_fast_kernel: the per-CPU choice between an operation's portable and fast paths —
// measured once, cached per CPU model in a JSON file (read back by Python's json), the
// margin the fast path must beat, the MOTIONGPT_KERNELS override, and a broken or
// unwritable cache that never stops the process.
#include <ATen/Parallel.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/common/test_env.h"
#include "trainer/runtime/kernel_choice.h"

namespace mg::test {
namespace {

class KernelChoice : public ::testing::Test {
 protected:
  void SetUp() override { reset_kernel_choices(); }
  void TearDown() override { reset_kernel_choices(); }
  // A measure returning `t` that counts its calls.
  std::function<KernelTimes()> times(double portable_s, double fast_s) {
    return [this, portable_s, fast_s] {
      ++measured_;
      return KernelTimes{portable_s, fast_s};
    };
  }
  TempDir dir_;
  int measured_ = 0;
};

TEST_F(KernelChoice, MeasuredOnceThenReadFromTheCache) {
  const std::string cache = dir_ / "sub/kernels.json";
  ScopedEnv env("MOTIONGPT_KERNEL_CACHE", cache);
  ScopedEnv no_force("MOTIONGPT_KERNELS", "auto");
  EXPECT_EQ(kernel_cache_path(), cache);
  EXPECT_TRUE(use_fast_kernel("op_a/1", times(2e-3, 1e-3)));
  EXPECT_FALSE(use_fast_kernel("op_b/1", times(1e-3, 2e-3)));
  EXPECT_EQ(measured_, 2);
  EXPECT_TRUE(use_fast_kernel("op_a/1", times(1e-3, 2e-3)));  // remembered by the process
  reset_kernel_choices();                                    // a new process: the file decides
  EXPECT_TRUE(use_fast_kernel("op_a/1", times(1e-3, 2e-3)));
  EXPECT_FALSE(use_fast_kernel("op_b/1", times(2e-3, 1e-3)));
  EXPECT_EQ(measured_, 2);
  EXPECT_TRUE(partial_leftovers(cache).empty());
  // The file as Python reads it: CPU model -> op at this thread count -> verdict and
  // both times.
  const std::string threads = std::to_string(at::get_num_threads());
  const CommandResult r = run_python(
      "import json\n"
      "c = json.load(open('" + cache + "'))\n"
      "cpu = '" + cpu_model_name() + "'\n"
      "a, b = c[cpu]['op_a/1@" + threads + "t'], c[cpu]['op_b/1@" + threads + "t']\n"
      "print(list(c) == [cpu], a['fast'], a['portable_s'], a['fast_s'], b['fast'])\n");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "True True 0.002 0.001 False\n");
  // Another thread count is another verdict, measured on its own.
  const int before = at::get_num_threads();
  at::set_num_threads(before == 1 ? 2 : 1);
  EXPECT_FALSE(use_fast_kernel("op_a/1", times(1e-3, 2e-3)));
  EXPECT_EQ(measured_, 3);
  at::set_num_threads(before);
  EXPECT_TRUE(use_fast_kernel("op_a/1", times(1e-3, 2e-3)));
  EXPECT_EQ(measured_, 3);
}

// The fast path must be at least 5% faster (kFastKernelMargin): a tie keeps the reference.
TEST_F(KernelChoice, TheFastPathMustBeatTheMargin) {
  ScopedEnv env("MOTIONGPT_KERNEL_CACHE", dir_ / "kernels.json");
  ScopedEnv no_force("MOTIONGPT_KERNELS", "auto");
  EXPECT_FALSE(use_fast_kernel("tie/1", times(1e-3, 1e-3)));
  EXPECT_FALSE(use_fast_kernel("near/1", times(1e-3, 0.97e-3)));
  EXPECT_TRUE(use_fast_kernel("clear/1", times(1e-3, 0.9e-3)));
}

TEST_F(KernelChoice, TheOverrideDecidesWithoutMeasuring) {
  ScopedEnv env("MOTIONGPT_KERNEL_CACHE", dir_ / "kernels.json");
  {
    ScopedEnv force("MOTIONGPT_KERNELS", "portable");
    EXPECT_FALSE(use_fast_kernel("op/1", times(2e-3, 1e-3)));
  }
  {
    ScopedEnv force("MOTIONGPT_KERNELS", "fast");
    EXPECT_TRUE(use_fast_kernel("op/1", times(1e-3, 2e-3)));
  }
  EXPECT_EQ(measured_, 0);
  ScopedEnv bad("MOTIONGPT_KERNELS", "fastest");
  try {
    use_fast_kernel("op/1", times(1e-3, 2e-3));
    FAIL() << "an unknown MOTIONGPT_KERNELS value was taken";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("MOTIONGPT_KERNELS"), std::string::npos) << e.what();
  }
}

// A cache that is not JSON (a cut write of an old version, a user's edit) is measured
// again and rewritten; one that cannot be written leaves the verdict to the process.
TEST_F(KernelChoice, ABrokenOrUnwritableCacheIsMeasuredAgain) {
  const std::string cache = dir_ / "kernels.json";
  write_file_atomically(cache, "{\"AMD EPYC\": {\"op/1\": ");
  {
    ScopedEnv env("MOTIONGPT_KERNEL_CACHE", cache);
    ScopedEnv no_force("MOTIONGPT_KERNELS", "auto");
    EXPECT_TRUE(use_fast_kernel("op/1", times(2e-3, 1e-3)));
    EXPECT_EQ(measured_, 1);
    const CommandResult r = run_python("import json\nprint(len(json.load(open('" + cache + "'))))\n");
    EXPECT_EQ(r.output, "1\n") << r.output;
  }
  reset_kernel_choices();
  ScopedEnv env(
      "MOTIONGPT_KERNEL_CACHE", dir_ / "not_a_dir.json/kernels.json");
  std::ofstream(dir_ / "not_a_dir.json") << "a file where the cache's folder would be";
  ScopedEnv no_force("MOTIONGPT_KERNELS", "auto");
  EXPECT_FALSE(use_fast_kernel("op/1", times(1e-3, 2e-3)));
  EXPECT_EQ(measured_, 2);
}

}  // namespace
}  // namespace mg::test
