// One run per work dir, with real processes: a run finds the work dir held by another
// process and exits 2 naming it (pipeline run, a stage, rank 0 of an external mpirun),
// and a lock left by a killed process is taken over with a warning.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

std::string host_name() {
  char buf[256] = "";
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// A work_dir_lock_holder process holding `dir` until kill().
class Holder {
 public:
  explicit Holder(const std::string& dir) {
    pipe_ = ::popen(("exec " + std::string(MG_LOCK_HOLDER) + " " + dir).c_str(), "r");
    char line[64] = "";
    if (pipe_ && std::fgets(line, sizeof line, pipe_)) std::sscanf(line, "held %d", &pid_);
  }
  ~Holder() { kill(SIGTERM); }
  int pid() const { return pid_; }
  void kill(int sig) {
    if (pid_ > 0) ::kill(pid_t(pid_), sig);
    pid_ = -1;
    if (pipe_) ::pclose(pipe_);
    pipe_ = nullptr;
  }

 private:
  FILE* pipe_ = nullptr;
  int pid_ = -1;
};

std::string tiny_config(const test::TempDir& dir, const std::string& work) {
  const std::string path = dir / "tiny.yaml";
  write_file_atomically(path, "run:\n  work_dir: " + work +
                                  "\n  seed: 3\ndata:\n  source: synthetic\n  synthetic:\n"
                                  "    clips_per_family: 2\n");
  return path;
}

TEST(WorkDirLock, AnotherRunIsRefusedNamingTheHolder) {
  test::TempDir dir;
  const std::string work = dir / "work", cfg = tiny_config(dir, work);
  Holder holder(work);
  ASSERT_GT(holder.pid(), 0);
  for (const std::string& cmd : {"pipeline run " + cfg + " --to prepare", "prepare --config " + cfg}) {
    auto r = test::run_command(test::motiongpt_bin() + " " + cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("in use by pid " + std::to_string(holder.pid()) + " on host " + host_name()),
              std::string::npos) << r.output;
    EXPECT_NE(r.output.find("test holder"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(work + "/config.yaml"));
  EXPECT_FALSE(fs::exists(work + "/motions.h5"));
  holder.kill(SIGTERM);
  auto r = test::run_command(test::motiongpt_bin() + " pipeline run " + cfg + " --to prepare");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(work + "/.motiongpt.lock"));  // released at the end
}

TEST(WorkDirLock, ALockOfAKilledProcessIsTakenOverWithAWarning) {
  test::TempDir dir;
  const std::string work = dir / "work", cfg = tiny_config(dir, work);
  Holder holder(work);
  ASSERT_GT(holder.pid(), 0);
  const int dead = holder.pid();
  holder.kill(SIGKILL);
  ASSERT_TRUE(fs::exists(work + "/.motiongpt.lock"));  // left behind
  auto r = test::run_command(test::motiongpt_bin() + " prepare --config " + cfg);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("taking over the lock left by pid " + std::to_string(dead)), std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(work + "/motions.h5"));
}

TEST(WorkDirLock, RankZeroOfAnExternalMpirunIsRefusedAndTheJobEnds) {
  if (test::run_command("command -v mpirun").exit_code != 0) GTEST_SKIP() << "no mpirun";
  test::TempDir dir;
  const std::string work = dir / "work", cfg = tiny_config(dir, work);
  Holder holder(work);
  ASSERT_GT(holder.pid(), 0);
  // Rank 0 alone takes the lock: refused, it ends the job instead of leaving rank 1
  // waiting in MPI.
  auto r = test::run_command("timeout 120 mpirun --allow-run-as-root --oversubscribe -np 2 " +
                             test::motiongpt_bin() + " finetune --config " + cfg);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.exit_code, 124) << "the job hung:\n" << r.output;
  EXPECT_NE(r.output.find("in use by pid " + std::to_string(holder.pid())), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mg
