// Run under `mpirun -np W` (W >= 2): ShardedAnswers gives every rank the answers one
// process gives, in prompt order, while each rank's source answers only its share.
// The stub's answer is a function of the prompt alone, as the generator's is.
#include <gtest/gtest.h>

#include <vector>

#include "core/error.h"
#include "tests/common/mpi_test_main.h"
#include "trainer/distributed/communicator.h"
#include "trainer/evaluate/sharded_answers.h"

namespace mg {
namespace {

class StubAnswers : public AnswerSource {
 public:
  std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override {
    std::vector<Answer> out;
    for (const EvalPrompt& p : prompts) {
      const int64_t k = int64_t(p.prompt.seed_key);
      Answer a;
      a.parsed = k % 3 != 0;
      for (int64_t c = 0; c < k % 5; ++c) a.codes.push_back(k * 10 + c);  // some answers empty
      if (k % 2) a.text = "caption \xc3\xa9 " + std::to_string(k);  // m2t answers: text, any bytes
      out.push_back(a);
    }
    seen += prompts.size();
    return out;
  }
  size_t seen = 0;
};

std::vector<EvalPrompt> prompts_of(size_t n) {
  std::vector<EvalPrompt> p(n);
  for (size_t i = 0; i < n; ++i) p[i].prompt.seed_key = 1000 + 7 * i;
  return p;
}

TEST(ShardedAnswers, EveryRankGetsTheSingleProcessAnswersInOrder) {
  ASSERT_EQ(test::world().kind(), "mpi");
  ASSERT_GE(test::world().size(), 2);
  const size_t W = size_t(test::world().size()), r = size_t(test::world().rank());
  for (size_t n : {size_t(0), size_t(1), W - 1, W, W + 1, size_t(64), size_t(65)}) {
    const std::vector<EvalPrompt> prompts = prompts_of(n);
    StubAnswers direct, inner;
    const std::vector<Answer> want = direct.answer(prompts);
    ShardedAnswers sharded(inner, test::world());
    const std::vector<Answer> got = sharded.answer(prompts);
    ASSERT_EQ(got.size(), n);
    for (size_t i = 0; i < n; ++i) {
      EXPECT_EQ(got[i].codes, want[i].codes) << "prompt " << i << " of " << n;
      EXPECT_EQ(got[i].parsed, want[i].parsed) << "prompt " << i << " of " << n;
      EXPECT_EQ(got[i].text, want[i].text) << "prompt " << i << " of " << n;
    }
    // Round robin: rank r answers prompts r, r + W, ...
    EXPECT_EQ(inner.seen, n > r ? (n - r + W - 1) / W : 0) << n;
  }
}

// The last rank's source fails: every rank's answer() throws instead of waiting for it.
class FailingOnLastRank : public StubAnswers {
 public:
  std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override {
    if (test::world().rank() == test::world().size() - 1) throw bad_input("no answer here");
    return StubAnswers::answer(prompts);
  }
};

TEST(ShardedAnswers, AFailureOnOneRankFailsEveryRank) {
  FailingOnLastRank inner;
  ShardedAnswers sharded(inner, test::world());
  EXPECT_THROW(sharded.answer(prompts_of(10)), Error);
  // The ranks are still in step: the next collective works.
  StubAnswers ok;
  ShardedAnswers again(ok, test::world());
  EXPECT_EQ(again.answer(prompts_of(5)).size(), 5u);
}

}  // namespace
}  // namespace mg
