// result_config_text: one "section.key: value" line per result-deciding setting, so a
// change of an excluded option leaves the text alone and a change of any other names the
// setting that changed.
#include <gtest/gtest.h>

#include "core/error.h"
#include "pipeline/config/config.h"

namespace mg {
namespace {

TEST(ResultConfigText, OneLinePerSettingWithoutTheExcludedOnes) {
  const Config c = parse_config("finetune:\n  log_every: 3\n  lr: 0.5\n  output: there\nlora:\n  rank: 4\n", "t");
  const std::string all = result_config_text(c, {"lora", "finetune"}, {});
  EXPECT_NE(all.find("lora.rank: 4\n"), std::string::npos) << all;
  EXPECT_NE(all.find("finetune.lr: 0.5\n"), std::string::npos) << all;
  EXPECT_NE(all.find("finetune.log_every: 3\n"), std::string::npos) << all;
  EXPECT_NE(all.find("lora.targets: [q_proj, v_proj]\n"), std::string::npos) << all;
  const std::string some = result_config_text(c, {"lora", "finetune"}, {"finetune.log_every", "finetune.output"});
  EXPECT_EQ(some.find("log_every"), std::string::npos) << some;
  EXPECT_EQ(some.find("there"), std::string::npos) << some;
  // A logging-only change leaves the text as it was; a result-deciding one does not.
  const Config d = parse_config("finetune:\n  log_every: 7\n  lr: 0.5\n  output: elsewhere\nlora:\n  rank: 4\n", "t");
  EXPECT_EQ(result_config_text(d, {"lora", "finetune"}, {"finetune.log_every", "finetune.output"}), some);
  const Config e = parse_config("finetune:\n  log_every: 3\n  lr: 0.25\n  output: there\nlora:\n  rank: 4\n", "t");
  EXPECT_NE(result_config_text(e, {"lora", "finetune"}, {"finetune.log_every", "finetune.output"}), some);
  // A whole sub-section.
  const Config v = parse_config("vqvae:\n  train:\n    lr: 0.5\n    steps: 9\n", "t");
  EXPECT_EQ(result_config_text(v, {"vqvae"}, {"vqvae.train"}), result_config_text(Config{}, {"vqvae"}, {"vqvae.train"}));
}

// One key of a section, as base-lm takes instruct.key_answer: that line only, any depth.
TEST(ResultConfigText, OneKeyOfASection) {
  const Config c = parse_config("instruct:\n  key_answer: keys_first\n  captions: all\n", "t");
  EXPECT_EQ(result_config_text(c, {"instruct.key_answer"}, {}), "instruct.key_answer: keys_first\n");
  EXPECT_EQ(result_config_text(Config{}, {"instruct.key_answer"}, {}), "instruct.key_answer: in_place\n");
  const Config v = parse_config("vqvae:\n  train:\n    lr: 0.5\n", "t");
  EXPECT_EQ(result_config_text(v, {"vqvae.train.lr"}, {}), "vqvae.train.lr: 0.5\n");
  const std::string model = result_config_text(v, {"vqvae.model"}, {});
  EXPECT_NE(model.find("vqvae.model.nb_code: "), std::string::npos) << model;
  EXPECT_EQ(model.find("train"), std::string::npos) << model;
  // The whole section is still there after a key was read from it.
  EXPECT_NE(result_config_text(v, {"vqvae.train.lr", "vqvae"}, {}).find("vqvae.train.steps"), std::string::npos);
  EXPECT_THROW(result_config_text(c, {"instruct.key_anwser"}, {}), Error);
}

TEST(ResultConfigText, AnExcludedKeyMustExistInsideTheSections) {
  const Config c;
  EXPECT_THROW(result_config_text(c, {"finetune"}, {"finetune.log_evry"}), Error);
  EXPECT_THROW(result_config_text(c, {"finetune"}, {"vqvae.train.log_every"}), Error);
}

}  // namespace
}  // namespace mg
