// parse_code_answer / parse_code_list: the strict rule (exactly "c1,...,cn", no leading
// zeros, every code < codebook) and the reference's lenient fallback (every digit run up
// to the first out-of-range value), on answers written by hand.
#include <gtest/gtest.h>

#include "core/error.h"
#include "trainer/generate/answer_parser.h"

namespace mg {
namespace {

using Codes = std::vector<int64_t>;

struct Parsed {
  const char* answer;
  Codes codes;
};
struct Refused {
  const char* answer;
  const char* reason;  // substring of the error
  Codes lenient;
};

// Each of `ok` parses strictly to its codes, each of `bad` is refused with its reason and
// read leniently to its codes, in `layout`.
void expect_parses(AnswerLayout layout, const std::vector<Parsed>& ok, const std::vector<Refused>& bad) {
  for (const Parsed& c : ok) {
    auto r = parse_code_answer(c.answer, 300, layout);
    EXPECT_TRUE(r.strict_ok) << c.answer << ": " << r.error;
    EXPECT_EQ(r.codes, c.codes) << c.answer;
  }
  for (const Refused& c : bad) {
    auto r = parse_code_answer(c.answer, 300, layout);
    EXPECT_FALSE(r.strict_ok) << c.answer;
    EXPECT_NE(r.error.find(c.reason), std::string::npos) << c.answer << " -> " << r.error;
    EXPECT_EQ(r.codes, c.lenient) << c.answer;
  }
}

TEST(AnswerParser, StrictAcceptsPlainListsAndSurroundingSpace) {
  auto a = parse_code_answer("12,5,299", 300);
  EXPECT_TRUE(a.strict_ok);
  EXPECT_EQ(a.error, "");
  EXPECT_EQ(a.codes, (Codes{12, 5, 299}));
  auto b = parse_code_answer("  0 \n", 300);  // what a decoded "▁0" + newline looks like
  EXPECT_TRUE(b.strict_ok);
  EXPECT_EQ(b.codes, (Codes{0}));
}

TEST(AnswerParser, StrictRejectsWithAReasonAndLenientRecovers) {
  struct Case {
    const char* answer;
    const char* reason;  // substring of the error
    Codes lenient;
  };
  const Case cases[] = {
      {"12, 5,7", "unexpected character ' '", {12, 5, 7}},
      {"Output: a sequence", "unexpected character 'O'", {}},
      {"Output: 3,4", "unexpected character 'O'", {3, 4}},
      {"3,4,", "trailing comma", {3, 4}},
      {"3,04", "leading zero", {3, 4}},
      {"00", "leading zero", {0}},
      {"3,300,5", "code 300 >= codebook size 300", {3}},   // lenient stops at the bad value
      {"", "empty answer", {}},
      {"   ", "empty answer", {}},
      {",3", "unexpected character ','", {3}},
      {"3,,4", "unexpected character ','", {3, 4}},
      {"12345678", "number too long", {}},                 // 12345678 >= 300: lenient stops
  };
  for (const Case& c : cases) {
    auto r = parse_code_answer(c.answer, 300);
    EXPECT_FALSE(r.strict_ok) << c.answer;
    EXPECT_NE(r.error.find(c.reason), std::string::npos) << c.answer << " -> " << r.error;
    EXPECT_EQ(r.codes, c.lenient) << c.answer;
  }
}

// Layouts (docs/method.md#answer-layouts): the codes come back in time order.
TEST(AnswerParser, ReversedAndKeysFirstAnswersComeBackInTimeOrder) {
  EXPECT_EQ(parse_code_answer("3,2,1", 300, AnswerLayout::Reversed).codes, (Codes{1, 2, 3}));
  // Past max_codes (a lenient parse only) the first codes the answer wrote are kept.
  EXPECT_EQ(parse_code_answer("1 2 3 4", 300, AnswerLayout::Time, 2).codes, (Codes{1, 2}));
  EXPECT_EQ(parse_code_answer("5 4 3 2 1", 300, AnswerLayout::Reversed, 3).codes, (Codes{3, 4, 5}));
  // keys_first: lenient places a key only where a ';' gives it a place.
  expect_parses(AnswerLayout::KeysFirst,
                {
                    {"91,206,7;15;;0,11;", {15, 91, 206, 0, 11, 7}},  // keys 1, 2 and 5 of the motion
                    {"5;;", {5}},
                    {"5;1,2;3", {1, 2, 5, 3}},
                    {" 4,4;;; \n", {4, 4}},
                },
                {
                    {"5;1", "1 keys need 2 runs after them, found 1", {1}},
                    {"5;1;2;3", "1 keys need 2 runs after them, found 3", {1, 5, 2, 3}},
                    {";1;2", "keys: empty answer", {1, 2}},
                    {"5,6", "2 keys need 3 runs after them, found 0", {5, 6}},
                    {"5;1,;2", "run 0: trailing comma", {1, 5, 2}},
                    {"5;1;300", "run 1: code 300 >= codebook size 300", {1, 5}},
                });
  // A plain list never takes ';'.
  EXPECT_FALSE(parse_code_answer("5;1;2", 300).strict_ok);
}

// keys_then_motion: lenient joins the runs as written.
TEST(AnswerParser, KeysThenMotionAnswersAreTheirRuns) {
  expect_parses(AnswerLayout::KeysThenMotion,
                {
                    {"91,206,7;15;91;206,0,11;7", {15, 91, 206, 0, 11, 7}},  // keys 1, 2 and 5 of the motion
                    {"5;;5", {5}},
                    {"5;1,2;5,3", {1, 2, 5, 3}},
                    {" 4,4;;4;4 \n", {4, 4}},
                },
                {
                    {"5;1", "1 keys need 2 runs after them, found 1", {1}},
                    {"5;1;3", "run 1 does not open with key 5", {1, 3}},
                    {"5;1;", "run 1 does not open with key 5", {1}},
                    {"5,6;;5;7", "run 2 does not open with key 6", {5, 7}},
                    {"5;1;5,", "run 1: trailing comma", {1, 5}},
                });
}

TEST(AnswerParser, CodeListForConditionsIsStrictAndNamesTheField) {
  EXPECT_EQ(parse_code_list("12,40,299", 300, "--codes"), (Codes{12, 40, 299}));
  EXPECT_EQ(parse_code_list(" 7 ", 300, "--codes"), (Codes{7}));
  for (const char* bad : {"12,300", "1,,2", "a,b", "", "5,", "012"}) {
    try {
      parse_code_list(bad, 300, "--codes");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << bad;
      EXPECT_EQ(e.field_name(), "--codes") << bad;
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mg
