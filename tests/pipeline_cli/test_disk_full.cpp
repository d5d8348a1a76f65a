// A full disk in any stage is exit 2 with a message naming the file, and leaves no
// partial output. The disk is "full" through a file-size limit (RLIMIT_FSIZE, SIGXFSZ
// ignored): writes past it fail with EFBIG, without root. prepare used to crash with
// SIGSEGV after its message (an HDF5 file id left open on the error path).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

#define EXPECT_CONTAINS(hay, needle) EXPECT_NE(std::string(hay).find(needle), std::string::npos) << (hay)

std::string config(const test::TempDir& dir, const std::string& extra = "") {
  const std::string path = dir / "c.yaml";
  write_file_atomically(path, "run:\n  work_dir: " + dir / "work" +
                                  "\n  seed: 5\ndata:\n  source: synthetic\n  synthetic:\n"
                                  "    clips_per_family: 12\n" + extra);
  return path;
}

TEST(DiskFull, PrepareExitsTwoNamingTheFileWithoutCrashingOrLeavingAPartialFile) {
  test::TempDir dir;
  const std::string cfg = config(dir), out = dir / "work/motions.h5";
  // A limit hit while the features are written, and one hit by a later dataset.
  for (int64_t limit : {int64_t(64) << 10, int64_t(1) << 20}) {
    auto r = test::run_command_with_file_limit(test::motiongpt_bin() + " prepare --config " + cfg, limit);
    EXPECT_EQ(r.exit_code, 2) << "limit " << limit << "\n" << r.output;
    EXPECT_CONTAINS(r.output, "motions.h5");
    EXPECT_CONTAINS(r.output, "File too large");
    EXPECT_CONTAINS(r.output, "free space");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(test::partial_leftovers(out).empty());
  }
  auto ok = test::run_command(test::motiongpt_bin() + " prepare --config " + cfg);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

TEST(DiskFull, VqvaeTrainCheckpointExitsTwoNamingTheFile) {
  test::TempDir dir;
  const std::string cfg = config(dir,
                                 "vqvae:\n  model:\n    nb_code: 16\n    code_dim: 16\n    width: 16\n"
                                 "    depth: 1\n  train:\n    steps: 2\n    batch: 4\n    window: 16\n"
                                 "    checkpoint_every: 1\n    val_every: 0\n");
  auto prep = test::run_command(test::motiongpt_bin() + " prepare --config " + cfg);
  ASSERT_EQ(prep.exit_code, 0) << prep.output;
  // metrics.csv's header fits; the first checkpoint's weights do not.
  auto r = test::run_command_with_file_limit(test::motiongpt_bin() + " vqvae-train --config " + cfg, 4096);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_CONTAINS(r.output, ".safetensors");
  EXPECT_CONTAINS(r.output, "File too large");
  EXPECT_FALSE(fs::exists(dir / "work/vqvae/vqvae.safetensors"));
}

}  // namespace
}  // namespace mg
