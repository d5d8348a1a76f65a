// The demo path (a BPE tokenizer trained on the data, since LLaMA's cannot ship) and the
// `--show` preview, through the library calls the stage uses.
#include <filesystem>

#include "core/atomic_file.h"
#include "dataprep/instruct/prompt_template.h"
#include "tests/common/test_env.h"
#include "tests/dataprep_instruct/instruct_test_data.h"

namespace mg {
namespace {

TEST(InstructDemo, TrainedTokenizerRoundTrips) {
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(40);
  InstructPaths p = test::write_instruct_data(d, dir.path());
  p.tokenizer = dir / "tokenizer.model";
  InstructOptions o = test::test_options();
  o.train_tokenizer = true;
  run_instruct(o, p, 3, 2, "");
  ASSERT_TRUE(std::filesystem::exists(p.tokenizer));
  Tokenizer tok(p.tokenizer);
  InstructionsFile f = read_instructions(p.output);
  EXPECT_EQ(f.tokenizer_sha256, tok.sha256());
  EXPECT_EQ(f.vocab_size, tok.vocab_size());
  EXPECT_LE(f.vocab_size, o.tokenizer_vocab_size);
  test::check_round_trip(d, f, tok);
  // Training is deterministic: a second run gives the same tokenizer and tokens.
  const std::string first = read_file(p.tokenizer);
  const std::vector<int32_t> tokens = f.splits["train"].tokens;
  run_instruct(o, p, 3, 1, "");
  EXPECT_EQ(read_file(p.tokenizer), first);
  EXPECT_EQ(read_instructions(p.output).splits["train"].tokens, tokens);
}

TEST(InstructDemo, PreviewPrintsExamplesAndWritesNothing) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(10);
  InstructPaths p = test::write_instruct_data(d, dir.path());
  InstructOptions o = test::test_options();
  const std::string text = preview_instruct(o, p, 1, 3);
  EXPECT_EQ(test::count_of(text, "=== example"), 3u) << text;
  EXPECT_NE(text.find("=== example 1/3: split train, task t2m, motion clip0"), std::string::npos) << text;
  EXPECT_NE(text.find(task_instruction(TaskKind::Init)), std::string::npos);
  EXPECT_NE(text.find("### Response:"), std::string::npos);
  EXPECT_NE(text.find(" tokens = BOS + "), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(p.output));
  EXPECT_FALSE(std::filesystem::exists(dir / "instructions.stats.json"));
}

}  // namespace
}  // namespace mg
