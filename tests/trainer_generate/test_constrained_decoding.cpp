// The claim: with constrained decoding an untrained model never emits an
// unparseable answer, over >= 1000 sampled sequences (the reference's `invalid literal
// for int()` cannot happen); unconstrained sampling on the same model reports the
// failures it sees. Run through run_generate (what `motiongpt generate` runs), with a
// short max_new_tokens so that some answers are cut off before EOS: those must say so.
// The answers are checked with a regex written here, not only with the project parser.
#include <gtest/gtest.h>

#include <cctype>
#include <iostream>
#include <map>
#include <regex>

#include "tests/common/test_env.h"
#include "tests/trainer_generate/generate_test_util.h"

namespace mg {
namespace {

const std::regex kFullAnswer("^(0|[1-9][0-9]*)(,(0|[1-9][0-9]*))*$");
const std::regex kCutAnswer("^(0|[1-9][0-9]*)(,(0|[1-9][0-9]*))*,?$");

int64_t count_codes(const std::string& answer) {
  int64_t n = 0;
  for (size_t i = 0; i < answer.size(); ++i)
    if (std::isdigit(static_cast<unsigned char>(answer[i])) && (i == 0 || answer[i - 1] == ',')) ++n;
  return n;
}

bool all_below(const std::string& answer, int64_t codebook) {
  std::string cur;
  for (char c : answer + ",") {
    if (c != ',') { cur += c; continue; }
    if (!cur.empty() && std::stoll(cur) >= codebook) return false;
    cur.clear();
  }
  return true;
}

struct Tally {
  int64_t ended = 0, cut = 0;
};

// Checks every result of a constrained run; returns how many ended / were cut off.
Tally check_constrained(const std::vector<SampleResult>& results, int64_t max_codes) {
  Tally t;
  for (const SampleResult& r : results) {
    const std::string& a = r.answer;
    EXPECT_TRUE(all_below(a, test::kTinyCodebook)) << r.prompt.name << ": " << a;
    EXPECT_LE(count_codes(a), max_codes) << r.prompt.name << ": " << a;
    EXPECT_FALSE(r.codes.empty()) << r.prompt.name;
    EXPECT_LE(int64_t(r.codes.size()), max_codes);
    for (int64_t c : r.codes) EXPECT_TRUE(c >= 0 && c < test::kTinyCodebook) << c;
    if (r.ended) {
      ++t.ended;
      EXPECT_TRUE(std::regex_match(a, kFullAnswer)) << r.prompt.name << ": '" << a << "'";
      EXPECT_TRUE(r.strict_ok) << r.prompt.name << ": " << r.error;
      EXPECT_EQ(r.error, "");
      EXPECT_EQ(int64_t(r.codes.size()), count_codes(a));
    } else {
      ++t.cut;
      EXPECT_TRUE(std::regex_match(a, kCutAnswer)) << r.prompt.name << ": '" << a << "'";
      EXPECT_FALSE(r.strict_ok);
      EXPECT_EQ(r.error.rfind("no EOS within max_new_tokens", 0), 0u) << r.prompt.name << ": " << r.error;
    }
  }
  return t;
}

class ConstrainedDecoding : public ::testing::Test {
 protected:
  void SetUp() override { MG_REQUIRE_FIXTURES(); }
};

TEST_F(ConstrainedDecoding, ThousandSampledAnswersFromAnUntrainedLlamaAllParse) {
  test::TempDir tmp("gen-1000");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::llama_tokenizer_path(), 16, 21);
  GenerateJob job = test::tiny_job(w);
  job.opts.max_new_tokens = 8;   // three codes of up to three digits need 11: some are cut
  job.opts.max_codes = 3;
  job.opts.batch_size = 100;
  job.opts.temperature = 1.0;    // the reference's top-k 200 and a flat-ish random model
  auto results = run_generate(job, test::mixed_prompts(1000), /*write_files=*/false);
  ASSERT_EQ(results.size(), 1000u);
  Tally t = check_constrained(results, job.opts.max_codes);
  EXPECT_GT(t.ended, 100) << "too few answers ended to show anything";
  EXPECT_GT(t.cut, 10) << "max_new_tokens never cut an answer off";
  std::cout << "constrained, LLaMA vocabulary: " << t.ended << " ended with EOS (all strict-parse), " << t.cut
            << " cut off at max_new_tokens (reported)\n";
}

TEST_F(ConstrainedDecoding, TrainedBpeVocabularyToo) {
  test::TempDir tmp("gen-bpe");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::train_small_bpe(tmp.path()), 16, 22);
  GenerateJob job = test::tiny_job(w);
  job.opts.max_new_tokens = 10;
  job.opts.max_codes = 4;
  job.opts.batch_size = 50;
  auto results = run_generate(job, test::mixed_prompts(200), false);
  Tally t = check_constrained(results, job.opts.max_codes);
  EXPECT_GT(t.ended, 20);
}

TEST_F(ConstrainedDecoding, UnconstrainedSamplingReportsItsFailures) {
  test::TempDir tmp("gen-free");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::llama_tokenizer_path(), 16, 21);
  GenerateJob job = test::tiny_job(w);
  job.opts.constrained = false;
  job.opts.max_new_tokens = 8;
  job.opts.batch_size = 50;
  job.opts.temperature = 1.0;
  auto results = run_generate(job, test::mixed_prompts(100), false);
  std::map<std::string, int64_t> reasons;
  int64_t failures = 0;
  for (const SampleResult& r : results) {
    for (int64_t c : r.codes) EXPECT_TRUE(c >= 0 && c < test::kTinyCodebook);  // lenient fallback
    if (r.strict_ok) {
      EXPECT_TRUE(r.ended);
      EXPECT_TRUE(std::regex_match(r.answer, kFullAnswer)) << r.answer;
      continue;
    }
    ++failures;
    EXPECT_FALSE(r.error.empty()) << r.prompt.name << ": '" << r.answer << "'";
    reasons[r.error.substr(0, r.error.find_first_of("'0123456789"))] += 1;
  }
  EXPECT_GT(failures, 50) << "a random model over 32000 pieces should rarely write a code list";
  std::cout << "unconstrained: " << failures << " of " << results.size() << " answers failed the strict parse:\n";
  for (const auto& [why, n] : reasons) std::cout << "  " << n << " x " << why << "\n";
}

}  // namespace
}  // namespace mg
