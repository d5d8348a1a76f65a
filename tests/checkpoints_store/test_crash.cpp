// Crash simulation: a child process saving checkpoints is SIGKILLed, and the parent
// checks that what is on disk is still a valid store — the previous checkpoint intact
// and found, no damaged directory under a checkpoint name.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "checkpoints/store/checkpoint_store.h"
#include "tests/checkpoints_store/store_test_util.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

void kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
}

TEST(CheckpointCrash, KilledInsideWriteFiles) {
  test::TempDir tmp("crash");
  CheckpointStore store(tmp.path(), 3);
  store.save(100, [](const std::string& d) { test::write_payload(d, 100); });
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // child: half of a checkpoint, then wait to be killed
    store.save(200, [&](const std::string& d) {
      std::ofstream(d + "/adapter.safetensors") << std::string(4096, 'h');
      std::ofstream(d + "/optimizer.safetensors") << "half";  // and no more
      char c = 'w';
      (void)!::write(pipefd[1], &c, 1);
      for (;;) ::pause();
    });
    ::_exit(3);
  }
  ::close(pipefd[1]);
  char c = 0;
  ASSERT_EQ(::read(pipefd[0], &c, 1), 1);  // the child is inside write_files
  ::close(pipefd[0]);
  kill_and_reap(pid);

  EXPECT_TRUE(fs::exists(tmp / "step-000200.partial"));
  EXPECT_FALSE(fs::exists(tmp / "step-000200"));
  EXPECT_EQ(store.latest_valid(), tmp / "step-000100");
  EXPECT_EQ(CheckpointStore::verify(tmp / "step-000100"), "");
  // The next save of that step starts afresh and succeeds.
  store.save(200, [](const std::string& d) { test::write_payload(d, 200); });
  EXPECT_EQ(store.latest_valid(), tmp / "step-000200");
  EXPECT_FALSE(fs::exists(tmp / "step-000200.partial"));
}

// Child: saves steps first, first+1, ... (keep_last 2) and reports each finished save on
// `fd`. Killed at a pseudo-random moment (0-400 ms, longer than a save's fsyncs); each trial
// continues the same store.
[[noreturn]] void save_forever(const std::string& root, int64_t first, int fd) {
  CheckpointStore store(root, 2);
  for (int64_t step = first; step < first + 100000; ++step) {
    store.save(step, [&](const std::string& d) {
      test::write_payload(d, step);
      std::ofstream(d + "/optimizer.safetensors", std::ios::binary)
          << std::string(size_t(64 * 1024 + step), char(step));
    });
    (void)!::write(fd, &step, sizeof step);
  }
  ::_exit(0);
}

TEST(CheckpointCrash, KilledAtRandomPoints) {
  test::TempDir tmp("crash");
  CheckpointStore store(tmp.path(), 2);
  std::mt19937 rng(1234);
  int64_t last_done = -1;
  for (int trial = 0; trial < 20; ++trial) {
    int pipefd[2];
    ASSERT_EQ(::pipe(pipefd), 0);
    const int64_t first = last_done + 1;
    pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(pipefd[0]);
      save_forever(tmp.path(), first, pipefd[1]);
    }
    ::close(pipefd[1]);
    ::usleep(useconds_t(std::uniform_int_distribution<int>(0, 400000)(rng)));
    kill_and_reap(pid);
    int64_t step;
    while (::read(pipefd[0], &step, sizeof step) == ssize_t(sizeof step)) last_done = step;
    ::close(pipefd[0]);

    for (const std::string& dir : store.list())  // no damaged directory under a step name
      EXPECT_EQ(CheckpointStore::verify(dir), "") << dir << " after trial " << trial;
    auto latest = store.latest_valid();
    if (last_done < 0) continue;
    ASSERT_TRUE(latest.has_value()) << "trial " << trial;
    EXPECT_GE(CheckpointStore::step_of(*latest), last_done) << "trial " << trial;
  }
  EXPECT_GT(last_done, 5) << "the children should have completed some saves";
}

}  // namespace
}  // namespace mg
