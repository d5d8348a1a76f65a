// Atomic writes: a temporary name per writer (two writers of one file never share one),
// leftovers of dead writers are removed, and a failure of the file system (here a
// file-size limit, as a full disk) is an exit-2 error naming the file, with nothing left.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_writer.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

// Runs `body` in a forked child whose file-size limit is `limit` bytes (SIGXFSZ ignored:
// a write past it fails with EFBIG, as on a full disk); returns the child's exit code,
// or 128 + signal.
template <class F>
int in_child_with_file_limit(int64_t limit, F body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{rlim_t(limit), RLIM_INFINITY};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    ::_exit(body());
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(AtomicFile, EveryWriterGetsItsOwnTemporaryName) {
  const std::string a = partial_path("/w/motions.h5"), b = partial_path("/w/motions.h5");
  EXPECT_NE(a, b);
  for (const std::string& p : {a, b}) {
    EXPECT_EQ(p.rfind("/w/motions.h5.", 0), 0u) << p;
    EXPECT_EQ(p.substr(p.size() - 8), ".partial") << p;  // .gitignore's *.partial
    EXPECT_NE(p.find("-" + std::to_string(::getpid()) + "-"), std::string::npos) << p;
  }
}

TEST(AtomicFile, ConcurrentWritersOfOneFileBothSucceed) {
  test::TempDir dir;
  const std::string path = dir / "config.yaml";
  std::vector<std::thread> writers;
  std::vector<int> failures(8, 0);
  for (int t = 0; t < 8; ++t)
    writers.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) {
        try {
          write_file_atomically(path, std::string(4096, char('a' + t)));
        } catch (const Error&) {
          ++failures[size_t(t)];
        }
      }
    });
  for (auto& w : writers) w.join();
  for (int f : failures) EXPECT_EQ(f, 0);
  const std::string content = read_file(path);
  EXPECT_EQ(content, std::string(4096, content[0]));  // one writer's whole file
  EXPECT_TRUE(test::partial_leftovers(path).empty());
}

TEST(AtomicFile, LeftoversOfDeadWritersAreRemoved) {
  test::TempDir dir;
  const std::string path = dir / "motions.h5";
  // A writer that died: a child that created its temporary file and exited.
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::ofstream(partial_path(path)) << "half";
    ::_exit(0);
  }
  ::waitpid(pid, nullptr, 0);
  const std::string mine = partial_path(path);  // a live writer's (this process)
  std::ofstream(mine) << "in progress";
  std::ofstream(dir / "motions.h5.otherhost-1-1.partial") << "another host's";
  std::ofstream(dir / "motions.h5.bak") << "not ours";
  ASSERT_EQ(test::partial_leftovers(path).size(), 3u);
  remove_stale_partials(path);
  std::vector<std::string> left = test::partial_leftovers(path);
  std::sort(left.begin(), left.end());
  ASSERT_EQ(left.size(), 2u);
  EXPECT_TRUE(fs::exists(mine));
  EXPECT_TRUE(fs::exists(dir / "motions.h5.otherhost-1-1.partial"));
  EXPECT_TRUE(fs::exists(dir / "motions.h5.bak"));
}

TEST(AtomicFile, FullDiskIsAnExitTwoErrorNamingTheFileAndLeavesNothing) {
  test::TempDir dir;
  const std::string path = dir / "big.bin";
  const int code = in_child_with_file_limit(1 << 16, [&] {
    try {
      write_file_atomically(path, std::string(1 << 20, 'x'));
    } catch (const Error& e) {
      const std::string msg = e.what();
      const bool named = msg.find(path + ":") == 0 && msg.find("File too large") != std::string::npos &&
                         msg.find("free space") != std::string::npos;
      return named ? e.exit_code() : 100;
    }
    return 101;
  });
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(test::partial_leftovers(path).empty());
}

TEST(FileWriter, AppendsAndReportsFailuresWithTheSystemsReason) {
  test::TempDir dir;
  const std::string path = dir / "metrics.csv";
  {
    FileWriter w(path);
    w.write("step\n");
    w.close();
  }
  {
    FileWriter w(path, FileWriter::Mode::Append);
    w.write("1\n");
    w.close();
  }
  EXPECT_EQ(read_file(path), "step\n1\n");
  try {
    FileWriter w(dir / "no/such/dir/x");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), kExitBadInput);
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mg
