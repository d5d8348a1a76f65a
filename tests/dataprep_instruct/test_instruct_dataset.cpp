// A generated dataset end to end with the real LLaMA tokenizer: every example decodes
// back to its source codes and condition, the same seed gives the same file, another
// seed other conditions, the stats add up, and h5py sees the documented layout.

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "dataprep/h5/instructions_file.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"
#include "tests/dataprep_instruct/instruct_test_data.h"

namespace mg {
namespace {

TEST(InstructDataset, RoundTripEveryExampleAllTasksAllCaptions) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(60);
  InstructPaths p = test::write_instruct_data(d, dir.path());
  InstructOptions o = test::test_options();
  o.tasks = {"t2m", "init", "last", "key", "inbetween", "m2t", "predict", "predict_notext", "inbetween_notext"};
  o.captions = "all";
  o.splits = {"train", "val", "test"};
  InstructReport rep = run_instruct(o, p, 1234, 2, "config: test");
  InstructionsFile f = read_instructions(p.output);
  ASSERT_EQ(f.splits.size(), 3u);
  EXPECT_EQ(rep.examples, f.splits["train"].examples() + f.splits["val"].examples() + f.splits["test"].examples());
  // captions: all -> one example per usable caption and task; no span here is too short.
  int64_t captions = 0;
  for (const auto& [name, idx] : d.codes.splits)
    for (int32_t seq : idx)
      for (int32_t k : d.motions.caption_motion) captions += k == seq;
  EXPECT_EQ(rep.examples + 9 * rep.stats.short_span_captions, 9 * captions);
  test::check_round_trip(d, f, Tokenizer(p.tokenizer));
  EXPECT_EQ(f.tokenizer_sha256, "9e556afd44213b6bd1be2b850ebbbd98f5481437a8021afaf58ee7fb1818d347");
  EXPECT_EQ(f.seed, 1234);
  EXPECT_EQ(f.bos_id, 1);
  EXPECT_EQ(f.eos_id, 2);
  EXPECT_EQ(f.vocab_size, 32000);
}

// instruct.reversed_tasks: those tasks' answers list the codes last to first; their
// conditions, and every other task, are as in time order.
TEST(InstructDataset, ReversedTasksAnswerLastToFirst) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(40);
  InstructPaths p = test::write_instruct_data(d, dir.path());
  InstructOptions o = test::test_options();
  o.tasks = {"t2m", "init", "last", "key", "inbetween"};
  o.reversed_tasks = {"last", "inbetween"};
  run_instruct(o, p, 1234, 2, "config: test");
  test::check_round_trip(d, read_instructions(p.output), Tokenizer(p.tokenizer), {TaskKind::Last, TaskKind::Inbetween});
  o.reversed_tasks = {"last", "last"};
  try {
    run_instruct(o, p, 1234, 2, "");
    FAIL() << "a task listed twice";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("instruct.reversed_tasks"), std::string::npos) << e.what();
  }
}

// instruct.key_answer: keys_first — key answers list the condition, then the runs around
// it; keys_then_motion — the condition, then the motion with a ';' before each key. Joined
// they are the source codes. A key task reversed as well is refused.
TEST(InstructDataset, KeyListAnswersJoinToTheSource) {
  MG_REQUIRE_FIXTURES();
  for (AnswerLayout layout : {AnswerLayout::KeysFirst, AnswerLayout::KeysThenMotion}) {
    SCOPED_TRACE(layout_name(layout));
    test::TempDir dir;
    test::InstructData d = test::make_instruct_data(40);
    InstructPaths p = test::write_instruct_data(d, dir.path());
    InstructOptions o = test::test_options();
    o.tasks = {"t2m", "init", "last", "key"};
    o.reversed_tasks = {"last"};
    o.key_answer = layout_name(layout);
    run_instruct(o, p, 1234, 2, "config: test");
    test::check_round_trip(d, read_instructions(p.output), Tokenizer(p.tokenizer), {TaskKind::Last}, layout);
    o.reversed_tasks = {"key"};
    try {
      run_instruct(o, p, 1234, 2, "");
      FAIL() << "a key task both reversed and " << o.key_answer;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("instruct.reversed_tasks"), std::string::npos) << e.what();
    }
  }
}

TEST(InstructDataset, ReferenceModeOneCaptionFourTasks) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(40);
  InstructPaths p = test::write_instruct_data(d, dir.path());
  InstructOptions o;  // reference tasks, one caption, train + val
  o.spans = "ignore";
  run_instruct(o, p, 7, 1, "");
  InstructionsFile f = read_instructions(p.output);
  ASSERT_EQ(f.splits.size(), 2u);
  for (const auto& [name, s] : f.splits) {
    ASSERT_EQ(s.examples(), 4 * int64_t(d.codes.splits[name].size())) << name;
    for (int64_t i = 0; i < s.examples(); i += 4) {
      // Four records per motion in task order, all with the same caption.
      for (int t = 0; t < 4; ++t) {
        EXPECT_EQ(s.task[i + t], t);
        EXPECT_EQ(s.motion[i + t], s.motion[i]);
        EXPECT_EQ(s.caption[i + t], s.caption[i]);
      }
    }
  }
  // spans: ignore pairs every caption with the whole sequence.
  for (auto& c : d.motions.caption_start) c = 0;
  for (auto& c : d.motions.caption_end) c = 0;
  test::check_round_trip(d, f, Tokenizer(p.tokenizer));
}

std::string key_condition_tokens(const InstructionSplit& s) {
  std::string out;
  for (int64_t i = 0; i < s.examples(); ++i)
    if (s.task[i] == uint8_t(TaskKind::Key))
      for (int64_t k = s.offsets[i]; k < s.offsets[i] + s.prompt_len[i]; ++k) out += std::to_string(s.tokens[k]) + " ";
  return out;
}

TEST(InstructDataset, SameSeedSameFileOtherSeedOtherConditions) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(50);
  InstructPaths p = test::write_instruct_data(d, dir.path());
  InstructOptions o = test::test_options();
  InstructPaths a = p, b = p, c = p;
  a.output = dir / "a.h5";
  b.output = dir / "b.h5";
  c.output = dir / "c.h5";
  run_instruct(o, a, 99, 1, "cfg");
  run_instruct(o, b, 99, 2, "cfg");  // thread count must not matter
  run_instruct(o, c, 100, 2, "cfg");
  // Same seed: the very same bytes (HDF5 object timestamps are off).
  EXPECT_EQ(read_file(a.output), read_file(b.output));
  InstructionsFile fa = read_instructions(a.output), fb = read_instructions(b.output),
                   fc = read_instructions(c.output);
  for (const char* split : {"train", "val"}) {
    const InstructionSplit &sa = fa.splits[split], &sb = fb.splits[split], &sc = fc.splits[split];
    EXPECT_EQ(sa.tokens, sb.tokens);
    EXPECT_EQ(sa.offsets, sb.offsets);
    EXPECT_EQ(sa.prompt_len, sb.prompt_len);
    EXPECT_EQ(sa.task, sb.task);
    EXPECT_EQ(sa.motion, sb.motion);
    EXPECT_EQ(sa.caption, sb.caption);
    EXPECT_NE(key_condition_tokens(sa), key_condition_tokens(sc)) << split;
  }
  EXPECT_NE(fa.splits["train"].caption, fc.splits["train"].caption);
  EXPECT_EQ(fa.seed, 99);
  EXPECT_EQ(fc.seed, 100);
  for (const InstructionsFile* f : {&fb, &fc}) {
    EXPECT_EQ(fa.tokenizer_sha256, f->tokenizer_sha256);
    EXPECT_EQ(fa.codes_sha256, f->codes_sha256);
    EXPECT_EQ(fa.motions_sha256, f->motions_sha256);
    EXPECT_EQ(fa.config_yaml, f->config_yaml);
  }
  // HDF5 stamps object modification times, so the bytes differ; the contents are equal.
}

}  // namespace
}  // namespace mg
