// Strict config loading: unknown keys, wrong types and out-of-range values are errors
// naming the key path; every shipped config loads; dumps read back identically.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "pipeline/config/binder.h"
#include "pipeline/config/config.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

std::string error_of(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    parse_config(yaml, "test.yaml", sets);
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    return e.what();
  }
  return "";
}

TEST(Config, UnknownKeyNamesPathAndNearestKey) {
  std::string e = error_of("data:\n  sorce: kit\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("data.sorce"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'data.source'"), std::string::npos) << e;
}

TEST(Config, UnknownSection) {
  std::string e = error_of("dta:\n  source: kit\n");
  EXPECT_NE(e.find("dta"), std::string::npos) << e;
  EXPECT_NE(e.find("'data'"), std::string::npos) << e;
}

TEST(Config, WrongTypeNamesKey) {
  std::string e = error_of("run:\n  seed: abc\n");
  EXPECT_NE(e.find("run.seed"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  EXPECT_NE(error_of("run:\n  seed: 1.5\n").find("run.seed"), std::string::npos);
  EXPECT_NE(error_of("data:\n  mirror: maybe\n").find("data.mirror"), std::string::npos);
  EXPECT_NE(error_of("data:\n  synthetic: 3\n").find("data.synthetic"), std::string::npos);
}

TEST(Config, OutOfRangeAndChoice) {
  std::string e = error_of("run:\n  threads: -1\n");
  EXPECT_NE(e.find("run.threads"), std::string::npos) << e;
  EXPECT_NE(e.find("minimum"), std::string::npos) << e;
  e = error_of("data:\n  source: mocap\n");
  EXPECT_NE(e.find("data.source"), std::string::npos) << e;
  EXPECT_NE(e.find("humanml3d"), std::string::npos) << e;
  e = error_of("vqvae:\n  train:\n    conv_algorithm: fft\n");
  EXPECT_NE(e.find("vqvae.train.conv_algorithm"), std::string::npos) << e;
  EXPECT_NE(e.find("winograd"), std::string::npos) << e;
}

// generate.key_candidates: 1 (one answer) by default, 1..64 taken, 0 and 65 refused
// naming the key.
TEST(Config, KeyCandidatesBounds) {
  EXPECT_EQ(parse_config("run:\n  seed: 3\n", "t").generate.key_candidates, 1);
  EXPECT_EQ(parse_config("generate:\n  key_candidates: 64\n", "t").generate.key_candidates, 64);
  for (const std::string v : {"0", "65", "many"})
    EXPECT_NE(error_of("generate:\n  key_candidates: " + v + "\n").find("generate.key_candidates"), std::string::npos)
        << v;
}

// The general-purpose tasks' settings: defaults, bounds, and task names checked where
// the tasks are listed.
TEST(Config, CaptionAndPredictSettings) {
  const Config d = parse_config("run:\n  seed: 3\n", "t");
  EXPECT_EQ(d.instruct.tasks, (std::vector<std::string>{"t2m", "init", "last", "key"}));  // the paper's four
  EXPECT_EQ(d.instruct.predict_min, 0.2);
  EXPECT_EQ(d.instruct.predict_max, 0.4);
  EXPECT_EQ(d.generate.max_caption_tokens, 64);
  EXPECT_EQ(d.generate.caption_temperature, 0.0);
  const Config c = parse_config("instruct:\n  tasks: [t2m, m2t, predict, predict_notext, inbetween_notext]\n"
                                "  predict_min: 0.1\n  predict_max: 0.5\n", "t");
  EXPECT_EQ(c.instruct.tasks.size(), 5u);
  for (const std::string bad : {"instruct:\n  predict_min: 0\n", "instruct:\n  predict_max: 0.1\n",
                                "instruct:\n  predict_max: 1.0\n"})
    EXPECT_NE(error_of(bad).find("instruct.predict_m"), std::string::npos) << bad;
  EXPECT_NE(error_of("instruct:\n  tasks: [t2m, captions]\n").find("instruct.tasks"), std::string::npos);
  EXPECT_NE(error_of("instruct:\n  tasks: [t2m, m2t]\n  reversed_tasks: [m2t]\n").find("instruct.reversed_tasks"),
            std::string::npos);
  for (const std::string bad : {"generate:\n  max_caption_tokens: 0\n", "generate:\n  caption_temperature: -1\n"})
    EXPECT_NE(error_of(bad).find("generate."), std::string::npos) << bad;
}

// vqvae.train.conv_algorithm: "auto" (the per-CPU kernel choice) is the default and a
// value; anything but the three is refused, naming the key and the choices.
TEST(Config, ConvAlgorithmTakesAuto) {
  EXPECT_EQ(parse_config("run:\n  seed: 3\n", "t").vqvae.train.conv_algorithm, "auto");
  for (const std::string v : {"auto", "winograd", "direct"})
    EXPECT_EQ(parse_config("vqvae:\n  train:\n    conv_algorithm: " + v + "\n", "t").vqvae.train.conv_algorithm, v);
  const std::string e = error_of("vqvae:\n  train:\n    conv_algorithm: fastest\n");
  EXPECT_NE(e.find("vqvae.train.conv_algorithm"), std::string::npos) << e;
  EXPECT_NE(e.find("auto"), std::string::npos) << e;
}

// The answer layout and answer noise keys: an unknown or repeated task, an unknown key
// layout, a key task both reversed and keys_first, and a share out of range are refused
// naming the key.
TEST(Config, AnswerLayoutsAndAnswerNoiseNameTheirKeys) {
  std::string e = error_of("instruct:\n  reversed_tasks: [last, final]\n");
  EXPECT_NE(e.find("instruct.reversed_tasks"), std::string::npos) << e;
  EXPECT_NE(e.find("final"), std::string::npos) << e;
  e = error_of("instruct:\n  reversed_tasks: [last, last]\n");
  EXPECT_NE(e.find("instruct.reversed_tasks"), std::string::npos) << e;
  EXPECT_NE(e.find("listed twice"), std::string::npos) << e;
  e = error_of("instruct:\n  key_answer: first\n");
  EXPECT_NE(e.find("instruct.key_answer"), std::string::npos) << e;
  EXPECT_NE(e.find("keys_first"), std::string::npos) << e;
  e = error_of("instruct:\n  key_answer: keys_first\n  reversed_tasks: [last, key]\n");
  EXPECT_NE(e.find("instruct.reversed_tasks"), std::string::npos) << e;
  EXPECT_NE(e.find("keys_first"), std::string::npos) << e;
  e = error_of("finetune:\n  answer_noise: 0.95\n");
  EXPECT_NE(e.find("finetune.answer_noise"), std::string::npos) << e;
  e = error_of("finetune:\n  answer_noise: -0.1\n");
  EXPECT_NE(e.find("finetune.answer_noise"), std::string::npos) << e;
  e = error_of("finetune:\n  key_list_weight: 0\n");
  EXPECT_NE(e.find("finetune.key_list_weight"), std::string::npos) << e;
  e = error_of("finetune:\n  key_list_weight: 2.5\n");
  EXPECT_NE(e.find("finetune.key_list_weight"), std::string::npos) << e;
}

// The launch keys of the stages that run on several ranks: a count below 1 is refused
// naming the key.
TEST(Config, RankCountsNameTheirKeys) {
  for (const char* section : {"finetune", "evaluate", "generate", "evaluator_train"}) {
    const std::string e = error_of(std::string(section) + ":\n  ranks: 0\n");
    EXPECT_NE(e.find(std::string(section) + ".ranks"), std::string::npos) << e;
  }
}

TEST(Config, InvalidYamlNamesLine) {
  std::string e = error_of("run:\n  name: [unclosed\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("line"), std::string::npos) << e;
}

TEST(Config, SetOverrides) {
  Config c = parse_config("run:\n  seed: 3\n", "t", {"run.seed=9", "data.synthetic.seed=11",
                                                     "data.source=kit"});
  EXPECT_EQ(c.run.seed, 9);
  EXPECT_EQ(c.data.synthetic.seed, 11);
  EXPECT_EQ(c.data.source, "kit");
  EXPECT_EQ(parse_config("run:\n  seed: 3\n", "t", {"evaluate.report_samples=64"}).evaluate.report_samples, 64);
  EXPECT_NE(error_of("run:\n  seed: 3\n", {"evaluate.report_samples=-1"}).find("evaluate.report_samples"), std::string::npos);
  const std::string base = "run:\n  name: x\n";
  EXPECT_NE(error_of(base, {"run.sed=1"}).find("did you mean 'run.seed'"), std::string::npos);
  EXPECT_NE(error_of(base, {"noequals"}).find("--set"), std::string::npos);
  EXPECT_NE(error_of(base, {"run.seed.x=1"}).find("run.seed"), std::string::npos);
}

TEST(Config, DumpRoundTrips) {
  Config c = parse_config("run:\n  seed: 5\n  name: x\ndata:\n  synthetic:\n    val_fraction: 0.2\n",
                          "t");
  std::string dumped = dump_config(c);
  Config back = parse_config(dumped, "dump");
  EXPECT_EQ(dump_config(back), dumped);
  EXPECT_EQ(back.run.seed, 5);
  EXPECT_DOUBLE_EQ(back.data.synthetic.val_fraction, 0.2);
  EXPECT_NE(dumped.find("val_fraction: 0.2\n"), std::string::npos) << dumped;
}

TEST(Config, WorkDirPaths) {
  Config c = parse_config("run:\n  work_dir: /tmp/w\n", "t");
  EXPECT_EQ(c.in_work_dir("motions.h5"), "/tmp/w/motions.h5");
  EXPECT_EQ(c.in_work_dir("/abs/file"), "/abs/file");
}

TEST(Config, Closest) {
  EXPECT_EQ(config::closest("lerning_rate", {"learning_rate", "warmup"}), "learning_rate");
  EXPECT_EQ(config::closest("zzzzzz", {"seed", "name"}), "");
}

// Every shipped config under configs/ loads strictly, and the embedded demo equals
// configs/demo.yaml.
TEST(Config, EveryShippedConfigLoads) {
  namespace fs = std::filesystem;
  int n = 0;
  for (const auto& entry : fs::directory_iterator(test::source_dir() + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(load_config(entry.path().string()));
    ++n;
  }
  EXPECT_GE(n, 1);
  EXPECT_EQ(embedded_demo_config(), read_file(test::source_dir() + "/configs/demo.yaml"));
  EXPECT_NO_THROW(load_config(""));
}

}  // namespace
}  // namespace mg
