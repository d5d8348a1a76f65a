// result_config_text: the sections as dump_config prints them, with excluded keys shown
// at their defaults, so that the text changes only with a result-deciding option.
#include <gtest/gtest.h>

#include "core/error.h"
#include "pipeline/config/config.h"

namespace mg {
namespace {

TEST(ResultConfigText, IsTheSectionsDumpWithExcludedKeysAtTheirDefaults) {
  const Config c = parse_config("finetune:\n  log_every: 3\n  lr: 0.5\n  output: there\nlora:\n  rank: 4\n", "t");
  EXPECT_EQ(result_config_text(c, {"lora", "finetune"}, {}), dump_config(c, "lora") + dump_config(c, "finetune"));
  Config expected = c;
  expected.finetune.log_every = FinetuneOptions().log_every;
  expected.finetune.output = FinetuneOptions().output;
  EXPECT_EQ(result_config_text(c, {"lora", "finetune"}, {"finetune.log_every", "finetune.output"}),
            dump_config(expected, "lora") + dump_config(expected, "finetune"));
  // A whole sub-section.
  const Config v = parse_config("vqvae:\n  train:\n    lr: 0.5\n    steps: 9\n", "t");
  EXPECT_EQ(result_config_text(v, {"vqvae"}, {"vqvae.train"}), dump_config(Config{}, "vqvae"));
}

TEST(ResultConfigText, AnExcludedKeyMustExistInsideTheSections) {
  const Config c;
  EXPECT_THROW(result_config_text(c, {"finetune"}, {"finetune.log_evry"}), Error);
  EXPECT_THROW(result_config_text(c, {"finetune"}, {"vqvae.train.log_every"}), Error);
  EXPECT_THROW(result_config_text(c, {"nosection"}, {}), Error);
}

}  // namespace
}  // namespace mg
