// `motiongpt --version` names the project version, the git commit, the libtorch version
// and whether that libtorch has CUDA; every output file records the same line.
#include <gtest/gtest.h>

#include <regex>

#include "core/build_info.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/instructions_file.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

TEST(CliVersion, PrintsVersionCommitLibtorchAndDevice) {
  test::TempDir dir("version");
  auto r = test::motiongpt_in(dir.path(), "--version");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch m;
  const std::regex line(R"(^motiongpt (\S+) \(git ([0-9a-f]{7,40}(-dirty)?|unknown), libtorch (\S+), (CPU|CUDA)\)\n$)");
  ASSERT_TRUE(std::regex_match(r.output, m, line)) << r.output;
  EXPECT_EQ(m[1].str(), MG_TEST_PROJECT_VERSION);
  EXPECT_EQ(m[4].str(), MG_TEST_TORCH_VERSION);
  const bool in_git = test::run_command("git -C '" + test::source_dir() + "' rev-parse HEAD").exit_code == 0;
  EXPECT_EQ(m[2].str() != "unknown", in_git) << r.output;
  EXPECT_EQ(r.output, build_version() + "\n");
  EXPECT_EQ(test::motiongpt_in(dir.path(), "--version extra").exit_code, 2);
}

// motions.h5 from a real `prepare`, codes.h5 and instructions.h5 from their writers: h5py
// reads the attribute `motiongpt_version` as the line --version prints.
TEST(CliVersion, Hdf5FilesRecordIt) {
  MG_REQUIRE_PYTHON("h5py");
  test::TempDir dir("version_h5");
  auto prep = test::motiongpt_in(dir.path(), "prepare " + test::write_tiny_config(dir.path(), "run"));
  ASSERT_EQ(prep.exit_code, 0) << prep.output;
  CodesFile codes;
  codes.ids = {"a"};
  codes.motion = {0};
  codes.start = {0};
  codes.codes = {3, 4};
  codes.offsets = {0, 2};
  codes.splits = {{"train", {0}}};
  write_codes(dir / "codes.h5", codes);
  InstructionsFile ins;
  ins.splits["train"] = {{1, 7, 8, 2}, {0, 4}, {2}, {0}, {0}, {0}};
  write_instructions(dir / "instructions.h5", ins);
  const std::string version = test::motiongpt_in(dir.path(), "--version").output;
  auto py = test::run_python("import h5py\nfor p in ['" + dir / "run/motions.h5" + "', '" + dir / "codes.h5" + "', '" +
                             dir / "instructions.h5" + "']:\n    print(h5py.File(p, 'r').attrs['motiongpt_version'])\n");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  EXPECT_EQ(py.output, version + version + version);
}

}  // namespace
}  // namespace mg
