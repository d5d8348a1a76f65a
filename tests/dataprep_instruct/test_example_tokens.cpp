// Token sequences with the real LLaMA tokenizer: [BOS] + encode(prompt + answer) + [EOS],
// prompt_len = len([BOS] + encode(prompt)); prompt tokens must be a prefix of the full
// tokens for our template, and a merge across the boundary is detected and handled.
#include "dataprep/instruct/example_tokens.h"
#include "dataprep/instruct/prompt_template.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

TEST(ExampleTokens, PromptIsAPrefixForEveryTask) {
  MG_REQUIRE_FIXTURES();
  Tokenizer tok(test::fixture("llama/tokenizer.model"));
  const std::vector<int16_t> codes = {315, 91, 406, 5, 0, 99};
  for (int t = 0; t < 5; ++t) {
    RenderedExample r = render_example(TaskKind(t), "a person walks forward.", {315, 99},
                                       codes.data(), codes.size());
    ExampleTokens e = tokenize_example(tok, r.prompt, r.answer);
    EXPECT_FALSE(e.boundary_merged) << t;
    std::vector<int> expected = {1};
    for (int id : tok.encode(r.prompt + r.answer)) expected.push_back(id);
    expected.push_back(2);
    EXPECT_EQ(e.tokens, expected);
    std::vector<int> prompt = tok.encode(r.prompt);
    EXPECT_EQ(e.prompt_len, 1 + int(prompt.size()));
    EXPECT_TRUE(std::equal(prompt.begin(), prompt.end(), e.tokens.begin() + 1));
    // The answer "315,91,406,5,0,99" is 17 characters, one token each.
    EXPECT_EQ(int(e.tokens.size()) - e.prompt_len - 1, 17);
    EXPECT_EQ(tok.decode({e.tokens.begin() + e.prompt_len, e.tokens.end() - 1}), r.answer);
  }
}

TEST(ExampleTokens, BoundaryMergeMovesPromptLenBack) {
  MG_REQUIRE_FIXTURES();
  Tokenizer tok(test::fixture("llama/tokenizer.model"));
  // "Hello wor" + "ld": LLaMA encodes "Hello world" as [▁Hello, ▁world], so the prompt's
  // own tokens [▁Hello, ▁wor] are not a prefix; the shared prefix is [▁Hello].
  ExampleTokens e = tokenize_example(tok, "Hello wor", "ld");
  EXPECT_TRUE(e.boundary_merged);
  EXPECT_EQ(e.tokens, (std::vector<int>{1, 15043, 3186, 2}));
  EXPECT_EQ(e.prompt_len, 2);
}

}  // namespace
}  // namespace mg
