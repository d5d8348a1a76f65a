// WorkDirLock within one process: what the lock file says, re-entrance, the token its
// children inherit, release. Two processes are tested in tests/pipeline_cli.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/json.h"
#include "core/work_dir_lock.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

TEST(WorkDirLock, RecordsItsHolderAndReleases) {
  test::TempDir dir;
  const std::string work = dir / "work";  // created by the lock
  {
    WorkDirLock lock(work, "pipeline run");
    EXPECT_TRUE(lock.took());
    EXPECT_EQ(lock.path(), fs::absolute(work + "/.motiongpt.lock").lexically_normal().string());
    const Json holder = Json::parse(read_file(lock.path()), "lock");
    EXPECT_EQ(holder.at("pid").as_int(), int64_t(::getpid()));
    EXPECT_EQ(holder.at("command").as_string(), "pipeline run");
    EXPECT_FALSE(holder.at("host").as_string().empty());
    EXPECT_FALSE(holder.at("started").as_string().empty());
    ASSERT_NE(std::getenv(WorkDirLock::env_name()), nullptr);
    EXPECT_EQ(holder.at("token").as_string(), std::getenv(WorkDirLock::env_name()));
    {
      WorkDirLock inner(work, "vqvae-train");  // the same process: joins
      EXPECT_FALSE(inner.took());
    }
    EXPECT_TRUE(fs::exists(lock.path()));  // the inner one did not release it
  }
  EXPECT_FALSE(fs::exists(work + "/.motiongpt.lock"));
  EXPECT_EQ(std::getenv(WorkDirLock::env_name()), nullptr);
  WorkDirLock again(work, "prepare");
  EXPECT_TRUE(again.took());
}

TEST(WorkDirLock, ALockFileLeftBehindIsTakenOver) {
  test::TempDir dir;
  // What a killed run leaves: the file, no flock.
  write_file_atomically(dir / ".motiongpt.lock",
                        "{\"pid\":999999,\"host\":\"h\",\"started\":\"t\",\"command\":\"prepare\",\"token\":\"x\"}\n");
  WorkDirLock lock(dir.path(), "pipeline run");
  EXPECT_TRUE(lock.took());
  EXPECT_EQ(Json::parse(read_file(lock.path())).at("pid").as_int(), int64_t(::getpid()));
}

}  // namespace
}  // namespace mg
