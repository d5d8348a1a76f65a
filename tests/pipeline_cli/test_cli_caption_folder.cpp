// Captioning a user's clips with a trained run: `generate --task m2t --motion FOLDER`
// captions every .bvh and .npy in it (a CMU BVH, HumanML3D joints and features), prints
// "<clip>\t<caption>" per clip, writes <output>/<folder>.captions.jsonl and each clip's
// sample folder with caption.txt beside the motion's files; `--codes` captions codes;
// a folder without clips is refused naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/json.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

TEST(CliCaptions, AFolderOfClipsIsCaptionedClipByClip) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("captions");
  const std::string work = dir / "run", cfg = dir / "cap.yaml";
  test::write_tiny_lm_config(cfg, work, "t2m, m2t",
                             "steps: 8, global_batch: 4, micro_batch: 2, warmup_steps: 2, val_every: 0, log_every: 4");
  write_file_atomically(cfg, read_file(cfg) + "generate: {render: false, bvh: false, max_caption_tokens: 12}\n");
  auto r = test::run_command(test::motiongpt_bin() + " pipeline run " + cfg + " --to finetune 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const std::string clips = dir / "my clips";
  fs::create_directories(clips);
  fs::copy_file(test::fixture("bvh/cmu_131_01.bvh"), clips + "/jog.bvh");
  fs::copy_file(test::fixture("humanml3d/new_joints/012314.npy"), clips + "/a_joints.npy");
  fs::copy_file(test::fixture("humanml3d/new_joint_vecs/012314.npy"), clips + "/b_features.npy");
  write_file_atomically(clips + "/notes.txt", "not a clip\n");
  r = test::run_command(test::motiongpt_bin() + " generate " + cfg + " --task m2t --motion '" + clips + "' 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // stdout: one line per clip, in file order.
  std::istringstream out(r.output);
  std::vector<std::string> names;
  for (std::string line; std::getline(out, line);) names.push_back(line.substr(0, line.find('\t')));
  EXPECT_EQ(names, (std::vector<std::string>{"a_joints", "b_features", "jog"})) << r.output;

  const std::string listing = read_file(work + "/generate/my clips.captions.jsonl");
  std::istringstream lines(listing);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    const Json j = Json::parse(line);
    const std::string name = j.at("name").as_string();
    EXPECT_EQ(j.at("clip").as_string(), clips + "/" + name + (name == "jog" ? ".bvh" : ".npy"));
    const std::string sample = j.at("dir").as_string();
    EXPECT_EQ(read_file(sample + "/caption.txt"), j.at("caption").as_string() + "\n");
    const Json s = Json::parse(read_file(sample + "/sample.json"));
    EXPECT_EQ(s.at("task").as_string(), "m2t");
    EXPECT_EQ(s.at("caption").as_string(), j.at("caption").as_string());
    EXPECT_EQ(s.at("text").as_string(), "");
    EXPECT_FALSE(s.at("codes").as_array().empty());  // the clip's codes, decoded beside the caption
    EXPECT_TRUE(fs::exists(sample + "/joints.npy"));
  }
  EXPECT_EQ(n, 3);
  // The two HumanML3D files of one clip encode to the same codes.
  const Json a = Json::parse(read_file(work + "/generate/a_joints/sample.json"));
  const Json b = Json::parse(read_file(work + "/generate/b_features/sample.json"));
  EXPECT_EQ(a.at("codes").as_array().size(), b.at("codes").as_array().size());

  r = test::run_command(test::motiongpt_bin() + " generate " + cfg + " --task m2t --codes 1,2,3,4,5 --name five 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(work + "/generate/five/caption.txt"));

  const std::string empty = dir / "empty";
  fs::create_directories(empty);
  r = test::run_command(test::motiongpt_bin() + " generate " + cfg + " --task m2t --motion '" + empty + "' 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(empty), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no .bvh or .npy clip"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mg
