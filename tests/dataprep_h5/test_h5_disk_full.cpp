// An HDF5 file whose writing fails on a full disk: an exit-2 error naming the file and
// the dataset, nothing left behind, and a process that goes on and ends cleanly. (A
// failed close used to leave an HDF5 file id that crashed the process at exit.) The
// disk is "full" through a file-size limit in a forked child (SIGXFSZ ignored).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "core/error.h"
#include "dataprep/h5/h5io.h"
#include "dataprep/h5/motions_file.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

MotionsFile file_of_rows(int64_t rows) {
  MotionsFile m;
  m.dataset = "synthetic";
  m.ids = {"walk_0000"};
  m.offsets = {0, rows};
  m.features.assign(size_t(rows * 263), 0.25f);
  for (auto* v : {&m.mean, &m.std, &m.mean_dataset, &m.std_dataset, &m.mean_meta, &m.std_meta})
    v->assign(263, 1.0f);
  m.splits = {{"train", {0}}, {"val", {}}, {"test", {}}};
  return m;
}

// The exit code of a child that writes `m` to `path` under a `limit`-byte file-size
// limit, then, without the limit, writes and reads back a small file: 2 when the first
// write failed with a message naming motions.h5 and the disk, 0 if it did not fail,
// 128 + signal on a crash.
int write_in_full_disk_child(const std::string& path, const MotionsFile& m, int64_t limit) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{rlim_t(limit), RLIM_INFINITY};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    int code = 0;
    try {
      write_motions(path, m);
    } catch (const Error& e) {
      const std::string msg = e.what();
      code = msg.rfind("motions.h5: ", 0) == 0 && msg.find("File too large") != std::string::npos
                 ? e.exit_code() : 100;
    }
    rl.rlim_cur = RLIM_INFINITY;  // space again: HDF5 is still usable
    ::setrlimit(RLIMIT_FSIZE, &rl);
    try {
      write_motions(path + ".small.h5", file_of_rows(2));
      if (read_motions(path + ".small.h5").rows(0) != 2) code = 101;
    } catch (const Error&) {
      code = 102;
    }
    std::exit(code);  // exit handlers run: this is where the old crash happened
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(H5DiskFull, AFailedWriteIsExitTwoAndTheProcessEndsCleanly) {
  test::TempDir dir;
  const std::string path = dir / "motions.h5";
  const MotionsFile m = file_of_rows(4000);  // ~4 MB of features
  for (int64_t limit : {int64_t(8) << 10, int64_t(256) << 10, int64_t(3) << 20}) {
    EXPECT_EQ(write_in_full_disk_child(path, m, limit), kExitBadInput) << "limit " << limit;
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(test::partial_leftovers(path).empty());
  }
}

TEST(H5Strings, TextThatIsNotUtf8IsRefusedNamingTheDatasetAndRow) {
  test::TempDir dir;
  MotionsFile m = file_of_rows(3);
  m.ids = {"caf\xe9"};  // a Latin-1 file name
  try {
    write_motions(dir / "motions.h5", m);
    FAIL() << "written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("motions.h5: /ids: row 0: not valid UTF-8: \"caf\\xE9\""),
              std::string::npos) << e.what();
    EXPECT_EQ(e.exit_code(), kExitBadInput);
  }
  EXPECT_TRUE(test::partial_leftovers(dir / "motions.h5").empty());
}

}  // namespace
}  // namespace mg
