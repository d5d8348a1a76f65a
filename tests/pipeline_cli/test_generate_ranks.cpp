// `generate` on 2 ranks makes the samples of 1 rank: the pipeline's --from-split mode
// with generate.ranks 2 (the stage launches mpirun itself) against generate.ranks 1 —
// the same index.json entries in the same order, the same answers and the same code
// files (rank 0 makes only its own share, so every second sample is rank 1's) and the
// same report.html, which plays in a browser; a --text prompt on 2 ranks (one rank has
// no prompt) still makes its sample; and the pages of --text and --prompts runs go beside
// the pipeline's without replacing it.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/json.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

TEST(GenerateRanks, TwoRanksMakeTheSamplesOfOne) {
  test::TempDir dir("granks");
  const std::string work = dir / "run", cfg = dir / "gen.yaml";
  auto r = test::make_tiny_trained_run(cfg, work, "generate: {samples_per_task: 3, render: false, temperature: 1.0,"
                                                  " batch_size: 4}\n");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command(test::motiongpt_bin() + " generate " + cfg +
                        " --from-split --set generate.ranks=2 --set generate.output=two 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("launching 2 ranks"), std::string::npos) << r.output;

  const Json one = Json::parse(read_file(work + "/generate/index.json"));
  const Json two = Json::parse(read_file(work + "/two/index.json"));
  ASSERT_EQ(one.size(), 12u);
  ASSERT_EQ(two.size(), one.size());
  for (size_t i = 0; i < one.size(); ++i) {
    const Json& a = one.as_array()[i];
    const Json& b = two.as_array()[i];
    const std::string name = a.at("name").as_string();
    EXPECT_EQ(b.at("name").as_string(), name);
    for (const char* k : {"task", "text"}) EXPECT_EQ(b.at(k).as_string(), a.at(k).as_string()) << name << k;
    EXPECT_EQ(b.at("parsed").as_bool(), a.at("parsed").as_bool()) << name;
    EXPECT_EQ(b.at("codes").as_int(), a.at("codes").as_int()) << name;
    EXPECT_EQ(b.at("dir").as_string(), work + "/two/" + name);
    const Json sa = Json::parse(read_file(a.at("dir").as_string() + "/sample.json"));
    const Json sb = Json::parse(read_file(b.at("dir").as_string() + "/sample.json"));
    EXPECT_EQ(sb.at("answer").as_string(), sa.at("answer").as_string()) << name;
    if (a.at("codes").as_int() > 0) {
      EXPECT_EQ(read_file(b.at("dir").as_string() + "/codes.npy"), read_file(a.at("dir").as_string() + "/codes.npy"))
          << name;
    }
  }

  // report.html is made from the written samples: the same page whichever rank wrote them,
  // and it plays in a browser with the joints of its first decoded sample (figure 1: the
  // ground truth comes first). Each split sample plays beside its ground truth.
  EXPECT_EQ(read_file(work + "/two/report.html"), read_file(work + "/generate/report.html"));
  const std::string page_text = read_file(work + "/two/report.html"), truth = "\"label\":\"ground truth\"";
  EXPECT_EQ(test::count_of(page_text, truth), one.size());
  for (size_t i = 0; i < one.size(); ++i)
    if (one.as_array()[i].at("codes").as_int() > 0) {
      const auto page = test::check_report_in_browser(work + "/two/report.html",
                                                      "--joints " + std::to_string(i) + " 1 '" + work + "/two/" +
                                                          one.as_array()[i].at("name").as_string() + "/joints.npy'");
      EXPECT_EQ(page.exit_code, 0) << page.output;
      break;
    }

  r = test::run_command(test::motiongpt_bin() + " generate " + cfg +
                        " --text 'a person walks.' --name walk --set generate.ranks=2 --set generate.output=text 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(work + "/text/walk/sample.json")) << r.output;
  EXPECT_TRUE(fs::exists(work + "/text/walk/report.html")) << r.output;  // its own page, beside its files

  // A prompt file's page is named after the file (the pipeline's page stays).
  write_file_atomically(dir / "mine.jsonl", "{\"text\": \"a person walks.\", \"name\": \"w\"}\n"
                                              "{\"text\": \"a person waves.\", \"task\": \"init\", \"codes\": [1], "
                                              "\"name\": \"v\"}\n");
  const std::string before = read_file(work + "/generate/report.html");
  r = test::run_command(test::motiongpt_bin() + " generate " + cfg + " --prompts '" + dir / "mine.jsonl" + "' 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(work + "/generate/report.html"), before);
  const auto mine = test::check_report_in_browser(work + "/generate/mine.report.html");
  EXPECT_EQ(mine.exit_code, 0) << mine.output;
}

}  // namespace
}  // namespace mg
