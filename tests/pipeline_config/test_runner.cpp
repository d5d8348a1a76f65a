// The stage runner's up-to-date check: the stamp must hold the fingerprint (result-
// deciding config + input hashes) and every output in the state it was recorded in.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "pipeline/stages/runner.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

Stage file_stage(const std::string& in, const std::string& out) {
  Stage s;
  s.name = "copy";
  s.sections = {"data"};
  s.inputs = [in](const Config&) { return std::vector<std::string>{in}; };
  s.outputs = [out](const Config&) { return std::vector<std::string>{out}; };
  return s;
}

bool up_to_date(const Stage& s, const Config& c) { return check_stamp(s, c).up_to_date; }
void stamp(const Stage& s, const Config& c) { record_stamp(s, c, stage_fingerprint(s, c)); }

Config config_in(const test::TempDir& dir, const std::string& more = "") {
  return parse_config("run:\n  work_dir: " + dir.path() + "\n" + more, "t");
}

TEST(Runner, StampTracksInputsConfigAndOutputs) {
  test::TempDir dir;
  Config c = config_in(dir);
  const std::string in = dir / "in.txt", out = dir / "out.txt";
  write_file_atomically(in, "one");
  Stage s = file_stage(in, out);
  EXPECT_FALSE(up_to_date(s, c));     // no output, no stamp
  write_file_atomically(out, "result");
  EXPECT_FALSE(up_to_date(s, c));     // no stamp yet
  stamp(s, c);
  EXPECT_TRUE(up_to_date(s, c));

  write_file_atomically(in, "two");   // input content changed
  EXPECT_FALSE(up_to_date(s, c));
  stamp(s, c);
  EXPECT_TRUE(up_to_date(s, c));

  EXPECT_FALSE(up_to_date(s, config_in(dir, "data:\n  mirror: true\n")));  // its section changed
  EXPECT_TRUE(up_to_date(s, config_in(dir, "  log_level: warn\n")));      // logging changes no output
  EXPECT_FALSE(up_to_date(s, config_in(dir, "  seed: 99\n")));

  fs::remove(out);                     // output deleted
  EXPECT_FALSE(up_to_date(s, c));
}

TEST(Runner, AnOutputChangedAfterTheStampMeansStale) {
  test::TempDir dir;
  Config c = config_in(dir);
  const std::string in = dir / "in", out = dir / "motions.h5";
  write_file_atomically(in, "x");
  write_file_atomically(out, std::string(1000, 'm'));
  Stage s = file_stage(in, out);
  stamp(s, c);
  ASSERT_TRUE(up_to_date(s, c));
  fs::resize_file(out, 500);           // truncated
  EXPECT_FALSE(up_to_date(s, c));
  write_file_atomically(out, std::string(1000, 'm'));  // replaced (same size and content)
  EXPECT_FALSE(up_to_date(s, c));
  stamp(s, c);
  EXPECT_TRUE(up_to_date(s, c));

  // A folder output: by its listing.
  Stage d = file_stage(in, dir / "adapter");
  make_dirs(dir / "adapter");
  write_file_atomically(dir / "adapter/a.safetensors", "weights");
  stamp(d, c);
  EXPECT_TRUE(up_to_date(d, c));
  write_file_atomically(dir / "adapter/a.safetensors", "damaged!");
  EXPECT_FALSE(up_to_date(d, c));
}

TEST(Runner, CorruptOrOldStampMeansStale) {
  test::TempDir dir;
  Config c = config_in(dir);
  Stage s = file_stage(dir / "in", dir / "out");
  write_file_atomically(dir / "in", "x");
  write_file_atomically(dir / "out", "y");
  stamp(s, c);
  ASSERT_TRUE(up_to_date(s, c));
  write_file_atomically(stamp_path(s, c), "{not json");
  EXPECT_FALSE(up_to_date(s, c));
  // A stamp of the first format (no version, outputs unrecorded).
  write_file_atomically(stamp_path(s, c), "{\"stage\": \"copy\", \"fingerprint\": \"" +
                                              stage_fingerprint(s, c) + "\", \"outputs\": [\"" +
                                              dir / "out" + "\"]}");
  EXPECT_FALSE(up_to_date(s, c));
}

TEST(Runner, ExcludedKeysAreNotPartOfTheFingerprint) {
  test::TempDir dir;
  Stage s;
  s.name = "train";
  s.sections = {"vqvae"};
  s.excluded_keys = {"vqvae.train.log_every"};
  const std::string base = stage_fingerprint(s, config_in(dir));
  EXPECT_EQ(stage_fingerprint(s, config_in(dir, "vqvae:\n  train:\n    log_every: 7\n")), base);
  EXPECT_NE(stage_fingerprint(s, config_in(dir, "vqvae:\n  train:\n    lr: 0.125\n")), base);
  s.excluded_keys = {"vqvae.train.no_such_key"};
  EXPECT_THROW(stage_fingerprint(s, config_in(dir)), Error);
}

// The real stages: options that only say how often to log, validate or save, or how to
// launch, leave a stage's fingerprint alone; options that shape the result do not.
TEST(Runner, PipelineStagesIgnoreOnlyResultFreeOptions) {
  test::TempDir dir;
  const Config base = config_in(dir);
  for (const Stage& s : all_stages())
    if (s.in_pipeline) {
      EXPECT_NO_THROW(stage_fingerprint(s, base)) << s.name;  // every key exists
    }
  struct Case {
    const char* stage;
    std::vector<std::string> same, different;
  };
  const std::vector<Case> cases = {
      {"vqvae-train",
       {"vqvae:\n  train:\n    log_every: 3\n    val_every: 5\n    val_max_clips: 2\n"
        "    checkpoint_every: 9\n    keep_checkpoints: 4\n",
        "  threads: 3\n  log_level: debug\n"},
       {"vqvae:\n  train:\n    lr: 0.125\n", "vqvae:\n  model:\n    width: 64\n", "  seed: 5\n"}},
      {"tokenize", {"vqvae:\n  train:\n    log_every: 3\n    lr: 0.125\n"}, {"vqvae:\n  model:\n    width: 64\n"}},
      {"finetune",
       {"finetune:\n  log_every: 3\n  val_every: 4\n  val_examples: 5\n  checkpoint_every: 6\n"
        "  keep_last: 7\n  resume: never\n  allow_resume_mismatch: true\n  ranks: 4\n"
        "  mpirun: /opt/mpirun\n  output: elsewhere\n"},
       {"finetune:\n  lr: 0.125\n", "finetune:\n  steps: 3\n", "lora:\n  rank: 4\n"}},
      {"prepare", {"data:\n  threads: 3\n"}, {"data:\n  mirror: true\n"}},
  };
  for (const Case& k : cases) {
    const Stage& s = *find_stage(k.stage);
    const std::string fp = stage_fingerprint(s, base);
    for (const std::string& more : k.same)
      EXPECT_EQ(stage_fingerprint(s, config_in(dir, more)), fp) << k.stage << " with\n" << more;
    for (const std::string& more : k.different)
      EXPECT_NE(stage_fingerprint(s, config_in(dir, more)), fp) << k.stage << " with\n" << more;
  }
}

}  // namespace
}  // namespace mg
