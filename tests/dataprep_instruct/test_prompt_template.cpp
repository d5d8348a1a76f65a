// The rendered text of every task, byte for byte against literal text written from
// docs/method.md#tasks-and-conditions (instructions, input format) and #prompt-template
// (Alpaca template, no trailing space or newline after "### Response:", answer appended
// directly).
#include "dataprep/instruct/prompt_template.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

const std::string kHead =
    "Below is an instruction that describes a task, paired with an input that provides further "
    "context. Write a response that appropriately completes the request.\n"
    "\n"
    "### Instruction:\n";

const std::vector<int16_t> kCodes = {315, 91, 406, 0, 511, 7};

std::string text_of(TaskKind task, const std::vector<int16_t>& condition) {
  RenderedExample r = render_example(task, "a person walks forward.", condition, kCodes.data(), kCodes.size());
  return r.prompt + r.answer;
}

TEST(PromptTemplate, TextToMotion) {
  EXPECT_EQ(text_of(TaskKind::T2M, {}),
            kHead +
                "Generate a sequence of motion tokens matching the following human motion description.\n"
                "\n"
                "### Input:\n"
                "a person walks forward.\n"
                "\n"
                "### Response:315,91,406,0,511,7");
}

TEST(PromptTemplate, InitialToken) {
  EXPECT_EQ(text_of(TaskKind::Init, {315}),
            kHead +
                "Generate a sequence of motion tokens matching the following human motion description given the initial token.\n"
                "\n"
                "### Input:\n"
                "a person walks forward.<Motion Token>315</Motion Token>\n"
                "\n"
                "### Response:315,91,406,0,511,7");
}

TEST(PromptTemplate, LastToken) {
  EXPECT_EQ(text_of(TaskKind::Last, {7}),
            kHead +
                "Generate a sequence of motion tokens matching the following human motion description given the last token.\n"
                "\n"
                "### Input:\n"
                "a person walks forward.<Motion Token>7</Motion Token>\n"
                "\n"
                "### Response:315,91,406,0,511,7");
}

// A reversed task (instruct.reversed_tasks): the same prompt, the answer last to first.
TEST(PromptTemplate, ReversedAnswer) {
  const RenderedExample forward = render_example(TaskKind::Last, "a person walks forward.", {7}, kCodes.data(), kCodes.size());
  const RenderedExample reversed =
      render_example(TaskKind::Last, "a person walks forward.", {7}, kCodes.data(), kCodes.size(),
                     AnswerLayout::Reversed);
  EXPECT_EQ(reversed.prompt, forward.prompt);
  EXPECT_EQ(reversed.answer, "7,511,0,406,91,315");
}

// instruct.key_answer: keys_first — the prompt as in place, the answer the keys and then
// the runs before, between and after them (empty where keys touch or end the motion);
// keys_then_motion — the keys, then the motion in time order with a ';' in place of the
// comma before each key (run 0 empty when the motion opens with one).
TEST(PromptTemplate, KeyListAnswers) {
  const std::vector<int16_t> keys = {91, 406, 7};
  const std::string caption = "a person walks forward.";
  const RenderedExample in_place = render_example(TaskKind::Key, caption, keys, kCodes.data(), kCodes.size());
  const auto answer = [&](AnswerLayout layout, const std::vector<size_t>& at) {
    const RenderedExample e = render_example(TaskKind::Key, caption, keys, kCodes.data(), kCodes.size(), layout, at);
    EXPECT_EQ(e.prompt, in_place.prompt);
    return e.answer;
  };
  EXPECT_EQ(answer(AnswerLayout::KeysFirst, {1, 2, 5}), "91,406,7;315;;0,511;");
  EXPECT_EQ(answer(AnswerLayout::KeysThenMotion, {1, 2, 5}), "91,406,7;315;91;406,0,511;7");
  EXPECT_EQ(render_example(TaskKind::Key, "a", {315}, kCodes.data(), kCodes.size(), AnswerLayout::KeysFirst, {0}).answer,
            "315;;91,406,0,511,7");
  EXPECT_EQ(render_example(TaskKind::Key, "a", {315}, kCodes.data(), kCodes.size(), AnswerLayout::KeysThenMotion, {0})
                .answer,
            "315;;315,91,406,0,511,7");
}

TEST(PromptTemplate, KeyTokens) {
  EXPECT_EQ(text_of(TaskKind::Key, {315, 91, 406}),
            kHead +
                "Generate a sequence of motion tokens matching the following human motion description given several key tokens.\n"
                "\n"
                "### Input:\n"
                "a person walks forward.<Motion Token>315,91,406</Motion Token>\n"
                "\n"
                "### Response:315,91,406,0,511,7");
}

TEST(PromptTemplate, Inbetween) {
  EXPECT_EQ(text_of(TaskKind::Inbetween, {315, 7}),
            kHead +
                "Generate a sequence of motion tokens matching the following human motion description given the initial and last tokens.\n"
                "\n"
                "### Input:\n"
                "a person walks forward.<Motion Token>315,7</Motion Token>\n"
                "\n"
                "### Response:315,91,406,0,511,7");
}

TEST(PromptTemplate, PredictGivesTheFirstCodesWithTheCaption) {
  EXPECT_EQ(text_of(TaskKind::Predict, {315, 91}),
            kHead +
                "Generate a sequence of motion tokens matching the following human motion description given its first tokens.\n"
                "\n"
                "### Input:\n"
                "a person walks forward.<Motion Token>315,91</Motion Token>\n"
                "\n"
                "### Response:315,91,406,0,511,7");
}

// The text-free tasks: the codes alone in the input, the caption nowhere.
TEST(PromptTemplate, TextFreeTasksHoldNoCaption) {
  EXPECT_EQ(text_of(TaskKind::PredictNoText, {315, 91}),
            kHead +
                "Generate the whole sequence of motion tokens of a human motion given its first tokens.\n"
                "\n"
                "### Input:\n"
                "<Motion Token>315,91</Motion Token>\n"
                "\n"
                "### Response:315,91,406,0,511,7");
  EXPECT_EQ(text_of(TaskKind::InbetweenNoText, {315, 7}),
            kHead +
                "Generate the whole sequence of motion tokens of a human motion given its initial and last tokens.\n"
                "\n"
                "### Input:\n"
                "<Motion Token>315,7</Motion Token>\n"
                "\n"
                "### Response:315,91,406,0,511,7");
}

// m2t: the motion's codes in, its caption out.
TEST(PromptTemplate, MotionToTextAnswersTheCaption) {
  EXPECT_EQ(text_of(TaskKind::M2T, kCodes),
            kHead +
                "Generate a description of the human motion given by the following motion tokens.\n"
                "\n"
                "### Input:\n"
                "<Motion Token>315,91,406,0,511,7</Motion Token>\n"
                "\n"
                "### Response:a person walks forward.");
}

TEST(PromptTemplate, NoInputTemplate) {
  EXPECT_EQ(render_prompt(task_instruction(TaskKind::T2M), ""),
            "Below is an instruction that describes a task. Write a response that appropriately "
            "completes the request.\n"
            "\n"
            "### Instruction:\n"
            "Generate a sequence of motion tokens matching the following human motion description.\n"
            "\n"
            "### Response:");
}

TEST(PromptTemplate, CodesAreCommaSeparatedDecimals) {
  EXPECT_EQ(format_codes(std::vector<int16_t>{}), "");
  EXPECT_EQ(format_codes(std::vector<int16_t>{5}), "5");
  EXPECT_EQ(format_codes(std::vector<int16_t>{10, 0, 511, 100}), "10,0,511,100");
}

}  // namespace
}  // namespace mg
