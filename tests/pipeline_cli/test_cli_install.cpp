// `cmake --install build --prefix P` gives a tree that works from PATH wherever it is
// moved: P/bin/motiongpt finds its libraries relative to itself.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/build_info.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

TEST(CliInstall, RelocatedInstallRunsFromPath) {
  test::TempDir dir("install");
  auto install = test::run_command(std::string("'") + MG_TEST_CMAKE + "' --install '" + MG_TEST_BUILD_DIR +
                                   "' --prefix '" + dir / "prefix" + "'");
  ASSERT_EQ(install.exit_code, 0) << install.output;
  for (const char* f : {"bin/motiongpt", "lib/motiongpt/libmotiongpt_cli.so", "lib/motiongpt/libmg_sentencepiece_shim.so",
                        "share/motiongpt/configs/demo.yaml"})
    EXPECT_TRUE(fs::exists(dir / "prefix/" + f)) << f;
  // Moved after installing, and nothing of the build tree on the way.
  fs::rename(dir / "prefix", dir / "moved");
  const std::string env = "PATH='" + dir / "moved/bin" + "':/usr/bin:/bin";
  auto run = [&](const std::string& args) { return test::run_command("cd '" + dir.path() + "' && " + env + " motiongpt " + args); };
  auto version = run("--version");
  EXPECT_EQ(version.exit_code, 0) << version.output;
  EXPECT_EQ(version.output, build_version() + "\n");
  auto show = run("config show " + dir / "moved/share/motiongpt/configs/kit.yaml" + " --section data");
  EXPECT_EQ(show.exit_code, 0) << show.output;
  EXPECT_NE(show.output.find("source: kit\n"), std::string::npos) << show.output;
  auto which = test::run_command(env + " sh -c 'command -v motiongpt'");
  EXPECT_EQ(which.output, dir / "moved/bin/motiongpt\n");
}

}  // namespace
}  // namespace mg
