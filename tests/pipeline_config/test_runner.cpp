// The stage runner's up-to-date check: outputs must exist and the stamp (config
// sections + input hashes) must match.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "pipeline/stages/runner.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

Stage file_stage(const std::string& in, const std::string& out) {
  Stage s;
  s.name = "copy";
  s.sections = {"data"};
  s.inputs = [in](const Config&) { return std::vector<std::string>{in}; };
  s.outputs = [out](const Config&) { return std::vector<std::string>{out}; };
  return s;
}

TEST(Runner, StampTracksInputsConfigAndOutputs) {
  test::TempDir dir;
  Config c = parse_config("run:\n  work_dir: " + dir.path() + "\n", "t");
  const std::string in = dir / "in.txt", out = dir / "out.txt";
  write_file_atomically(in, "one");
  Stage s = file_stage(in, out);
  EXPECT_FALSE(stage_up_to_date(s, c));     // no output, no stamp
  write_file_atomically(out, "result");
  EXPECT_FALSE(stage_up_to_date(s, c));     // no stamp yet
  record_stamp(s, c);
  EXPECT_TRUE(stage_up_to_date(s, c));

  write_file_atomically(in, "two");         // input content changed
  EXPECT_FALSE(stage_up_to_date(s, c));
  record_stamp(s, c);
  EXPECT_TRUE(stage_up_to_date(s, c));

  Config other = parse_config("run:\n  work_dir: " + dir.path() + "\ndata:\n  mirror: true\n", "t");
  EXPECT_FALSE(stage_up_to_date(s, other));  // its config section changed
  Config unrelated = parse_config("run:\n  work_dir: " + dir.path() + "\n  log_level: warn\n", "t");
  EXPECT_TRUE(stage_up_to_date(s, unrelated));  // logging does not change outputs
  Config reseeded = parse_config("run:\n  work_dir: " + dir.path() + "\n  seed: 99\n", "t");
  EXPECT_FALSE(stage_up_to_date(s, reseeded));

  std::filesystem::remove(out);              // output deleted
  EXPECT_FALSE(stage_up_to_date(s, c));
}

TEST(Runner, CorruptStampMeansStale) {
  test::TempDir dir;
  Config c = parse_config("run:\n  work_dir: " + dir.path() + "\n", "t");
  Stage s = file_stage(dir / "in", dir / "out");
  write_file_atomically(dir / "in", "x");
  write_file_atomically(dir / "out", "y");
  record_stamp(s, c);
  write_file_atomically(stamp_path(s, c), "{not json");
  EXPECT_FALSE(stage_up_to_date(s, c));
}

}  // namespace
}  // namespace mg
