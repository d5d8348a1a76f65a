// run_generate end to end on a tiny world with the trained BPE tokenizer: the files of
// every sample open in numpy / PIL with the shapes and dtypes generate.h promises,
// agree with each other and with sample.json, and motion.bvh reads back with the
// project's BVH reader (same frames, same root trajectory).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "dataprep/bvh/bvh_reader.h"
#include "dataprep/npy/npy.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"
#include "tests/trainer_generate/generate_test_util.h"
#include "trainer/generate/sample_writer.h"
#include "trainer/vqvae/decode.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

std::vector<PromptSpec> three_prompts() {
  PromptSpec t2m{"walk", "a person walks forward.", TaskKind::T2M, {}};
  PromptSpec init{"init", "someone jumps.", TaskKind::Init, {17, 250}};
  PromptSpec key{"key", "a man waves.", TaskKind::Key, {3, 99, 180}};
  return {t2m, init, key};
}

// The windows marked as the condition's, per task shape; in-betweening's first and last
// poses as instruct.init_codes / last_codes divide the condition.
TEST(ConditionWindows, FollowTheConditionsShapeAndSplit) {
  using W = std::vector<int64_t>;
  const W codes = {5, 6, 7, 8, 9};
  EXPECT_EQ(condition_windows(TaskKind::Init, codes, {5, 6}, {}), (W{0, 1}));
  EXPECT_EQ(condition_windows(TaskKind::Predict, codes, {5, 6, 7}, {}), (W{0, 1, 2}));
  EXPECT_EQ(condition_windows(TaskKind::Last, codes, {9}, {}), (W{4}));
  EXPECT_EQ(condition_windows(TaskKind::Inbetween, codes, {5, 9}, {}), (W{0, 4}));
  EXPECT_EQ(condition_windows(TaskKind::Inbetween, codes, {5, 6, 9}, {2, 1}), (W{0, 1, 4}));
  EXPECT_EQ(condition_windows(TaskKind::InbetweenNoText, codes, {5, 8, 9}, {1, 2}), (W{0, 3, 4}));
  // A two-code answer to a 2 + 2 condition (the runs overlap): each window once.
  EXPECT_EQ(condition_windows(TaskKind::Inbetween, {5, 9}, {5, 9, 5, 9}, {2, 2}), (W{0, 1}));
  EXPECT_EQ(condition_windows(TaskKind::Key, codes, {6, 9}, {}), (W{1, 4}));
  EXPECT_EQ(condition_windows(TaskKind::Key, codes, {9, 6}, {}), (W{4}));  // in order only
  EXPECT_TRUE(condition_windows(TaskKind::T2M, codes, {}, {}).empty());
  EXPECT_EQ(condition_frames(TaskKind::Inbetween, codes, {5, 6, 9}, {2, 1}, 2), (W{0, 1, 2, 3, 8, 9}));
}

TEST(GenerateFiles, EverySampleOpensAndAgrees) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy,PIL");
  test::TempDir tmp("gen-files");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::train_small_bpe(tmp.path()), 16, 5);
  GenerateJob job = test::tiny_job(w);
  job.opts.max_new_tokens = 40;
  job.opts.max_codes = 6;
  auto results = run_generate(job, three_prompts());
  ASSERT_EQ(results.size(), 3u);
  for (const SampleResult& r : results) {
    SCOPED_TRACE(r.prompt.name);
    ASSERT_EQ(r.dir, job.output_dir + "/" + r.prompt.name);
    ASSERT_FALSE(r.codes.empty());
    const int64_t frames = 4 * int64_t(r.codes.size());
    ASSERT_EQ(int64_t(r.features.size()), frames * 263);
    ASSERT_EQ(int64_t(r.joints.size()), frames * 22 * 3);
    // The BVH reads back: same frame count at 20 fps, root trajectory to the file's 6 decimals.
    RawClip clip = read_bvh_clip(r.dir + "/motion.bvh");
    ASSERT_EQ(clip.frames, frames);
    ASSERT_EQ(clip.joints, 22);
    for (int64_t t = 0; t < frames; ++t)
      for (int a = 0; a < 3; ++a)
        ASSERT_NEAR(clip.positions[size_t(t * 66 + a)], r.joints[size_t(t * 66 + a)], 2e-6) << "frame " << t;
    // Highlighted frames: the condition's windows (init: the first ones; key: where the
    // answer holds the key codes in order, the first match).
    std::vector<int64_t> expect;
    size_t next_key = 0;
    for (size_t wi = 0; wi < r.codes.size(); ++wi) {
      bool hit = false;
      if (r.prompt.task == TaskKind::Init) hit = wi < r.prompt.condition.size();
      if (r.prompt.task == TaskKind::Key && next_key < r.prompt.condition.size() &&
          r.codes[wi] == r.prompt.condition[next_key])
        hit = true, ++next_key;
      for (int64_t u = 0; hit && u < 4; ++u) expect.push_back(int64_t(wi) * 4 + u);
    }
    EXPECT_EQ(condition_frames(r, ConditionSplit{}, 4), expect);
  }
  // numpy, PIL and json read every file; the checks are in the script.
  std::string script =
      "import json, numpy as np\n"
      "from PIL import Image\n"
      "root = '" + job.output_dir + "'\n"
      "for name in ['walk', 'init', 'key']:\n"
      "    d = root + '/' + name\n"
      "    s = json.load(open(d + '/sample.json'))\n"
      "    c = np.load(d + '/codes.npy'); f = np.load(d + '/features.npy'); j = np.load(d + '/joints.npy')\n"
      "    L = c.shape[0]\n"
      "    assert c.dtype == np.int64 and c.ndim == 1 and L > 0, (name, c.dtype, c.shape)\n"
      "    assert f.dtype == np.float32 and f.shape == (4 * L, 263), (name, f.dtype, f.shape)\n"
      "    assert j.dtype == np.float32 and j.shape == (4 * L, 22, 3), (name, j.dtype, j.shape)\n"
      "    assert np.isfinite(f).all() and np.isfinite(j).all(), name\n"
      "    assert s['name'] == name and s['codes'] == c.tolist() and s['frames'] == 4 * L, (name, s)\n"
      "    assert ((c >= 0) & (c < 300)).all(), name\n"
      "    g = Image.open(d + '/motion.gif')\n"
      "    assert g.format == 'GIF' and g.n_frames == 4 * L and g.size == (96, 96), (name, g.format, g.n_frames, g.size)\n"
      "    g.seek(g.n_frames - 1); g.load()\n"
      "    p = Image.open(d + '/strip.png'); p.load()\n"
      "    assert p.format == 'PNG' and p.size[0] > p.size[1] > 0, (name, p.size)\n"
      "    print(name, s['task'], L, s['parsed'], s['condition'], s['condition_frames'][:4])\n"
      "print('ok')\n";
  test::CommandResult py = test::run_python(script);
  EXPECT_EQ(py.exit_code, 0) << py.output;
  EXPECT_NE(py.output.find("ok"), std::string::npos) << py.output;
  // The codes file also reads back with the project's reader, equal to the result.
  NpyArray codes = read_npy(results[1].dir + "/codes.npy");
  ASSERT_EQ(codes.dtype, "<i8");
  ASSERT_EQ(codes.data.size(), results[1].codes.size());
  for (size_t i = 0; i < codes.data.size(); ++i) EXPECT_EQ(int64_t(codes.data[i]), results[1].codes[i]);
  // Nothing half-written is left beside the samples.
  for (const auto& e : fs::recursive_directory_iterator(job.output_dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// m2t: a random model answers a motion's codes with free text (no code grammar), cut at
// generate.max_caption_tokens, not at max_new_tokens; the sample is the motion captioned
// with caption.txt beside it, and sample.json / the index carry the caption.
TEST(GenerateFiles, CaptionsAreFreeTextBesideTheMotionCaptioned) {
  MG_REQUIRE_FIXTURES();
  test::TempDir tmp("gen-captions");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::llama_tokenizer_path(), 16, 6);
  GenerateJob job = test::tiny_job(w);
  job.opts.max_new_tokens = 3;
  job.opts.max_caption_tokens = 9;
  job.opts.render = false;
  const PromptSpec caption{"cap", "", TaskKind::M2T, {5, 17, 250, 17}};
  const PromptSpec t2m{"walk", "a person walks forward.", TaskKind::T2M, {}};
  const auto results = run_generate(job, {caption, t2m});
  ASSERT_EQ(results.size(), 2u);
  const SampleResult& c = results[0];
  EXPECT_EQ(c.codes, caption.condition);  // the motion captioned, not an answer's codes
  EXPECT_EQ(int64_t(c.features.size()), 4 * 4 * 263);
  // A random model over 32000 pieces does not end within 9 tokens; its caption is text.
  EXPECT_FALSE(c.ended);
  EXPECT_FALSE(c.strict_ok);
  EXPECT_NE(c.error.find("max_caption_tokens"), std::string::npos) << c.error;
  const std::vector<int> ids = Tokenizer(w.tokenizer).encode(c.answer);
  EXPECT_GT(ids.size(), 3u) << c.answer;  // more than max_new_tokens: the caption's own limit
  EXPECT_LE(ids.size(), 12u) << c.answer;
  EXPECT_TRUE(std::any_of(c.answer.begin(), c.answer.end(), [](char ch) { return !std::isdigit(static_cast<unsigned char>(ch)) && ch != ','; }))
      << c.answer;
  EXPECT_EQ(read_file(c.dir + "/caption.txt"), c.answer + "\n");
  const Json s = Json::parse(read_file(c.dir + "/sample.json"));
  EXPECT_EQ(s.at("caption").as_string(), c.answer);
  EXPECT_EQ(s.at("answer_order").as_string(), "caption");
  EXPECT_EQ(sample_index_entry(c).at("caption").as_string(), c.answer);
  EXPECT_FALSE(sample_index_entry(results[1]).contains("caption"));
  EXPECT_LE(results[1].codes.size(), 3u);  // the t2m answer keeps max_new_tokens
  // Captions are greedy by default (generate.caption_temperature 0): another seed gives
  // the same caption; sampled, the seed decides.
  job.seed = 99;
  EXPECT_EQ(run_generate(job, {caption}, false)[0].answer, c.answer);
  job.opts.caption_temperature = 1.0;
  const std::string sampled = run_generate(job, {caption}, false)[0].answer;
  EXPECT_EQ(run_generate(job, {caption}, false)[0].answer, sampled);
  job.seed = 100;
  EXPECT_NE(run_generate(job, {caption}, false)[0].answer, sampled);
  // A caption task with text is refused.
  PromptSpec texted = caption;
  texted.text = "a person walks.";
  EXPECT_THROW(run_generate(job, {texted}, false), Error);
}

// instruct.reversed_tasks: the model's answer (the same text, the prompt being the same)
// lists codes last to first; the result's codes, the decoded motion and sample.json are in
// time order, and sample.json says which order the answer had.
TEST(GenerateFiles, ReversedTaskAnswersAreTurnedIntoTimeOrder) {
  MG_REQUIRE_FIXTURES();
  test::TempDir tmp("gen-rev");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::train_small_bpe(tmp.path()), 16, 5);
  GenerateJob job = test::tiny_job(w);
  job.opts.max_new_tokens = 40;
  job.opts.max_codes = 6;
  const std::vector<PromptSpec> prompts = {{"last", "a person walks forward.", TaskKind::Last, {17}},
                                           {"init", "someone jumps.", TaskKind::Init, {17}}};
  const auto forward = run_generate(job, prompts, false);
  InstructOptions layout;
  layout.reversed_tasks = {"last"};
  job.layouts = AnswerLayouts(layout);
  job.output_dir = tmp / "reversed";
  const auto reversed = run_generate(job, prompts);
  ASSERT_EQ(reversed.size(), 2u);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(reversed[i].answer, forward[i].answer);
  ASSERT_FALSE(forward[0].codes.empty());
  EXPECT_EQ(reversed[0].codes, std::vector<int64_t>(forward[0].codes.rbegin(), forward[0].codes.rend()));
  EXPECT_EQ(reversed[1].codes, forward[1].codes);
  EXPECT_EQ(reversed[0].features, MotionGenerator(job).decoder().decode(reversed[0].codes).features);
  const Json last = Json::parse(read_file(reversed[0].dir + "/sample.json"));
  EXPECT_EQ(last.at("answer_order").as_string(), "reversed");
  EXPECT_EQ(last.at("answer").as_string(), forward[0].answer);
  std::vector<int64_t> written;
  for (const Json& c : last.at("codes").as_array()) written.push_back(c.as_int());
  EXPECT_EQ(written, reversed[0].codes);
  EXPECT_EQ(Json::parse(read_file(reversed[1].dir + "/sample.json")).at("answer_order").as_string(), "time");
}

// instruct.key_answer: keys_first — constrained answers of the key task list K codes and
// then exactly K+1 runs ("k1,..;s0;..;sK"); the result's codes are the runs and keys
// joined in time order (joined here by hand), other tasks are plain lists, and sample.json
// says which layout the answer had. A tokenizer without a ';' piece is refused up front.
TEST(GenerateFiles, KeysFirstAnswersAreJoinedIntoTimeOrder) {
  MG_REQUIRE_FIXTURES();
  test::TempDir tmp("gen-keys");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::llama_tokenizer_path(), 16, 5);
  GenerateJob job = test::tiny_job(w);
  job.opts.max_new_tokens = 80;
  job.opts.max_codes = 12;
  InstructOptions layout;
  layout.key_answer = "keys_first";
  job.layouts = AnswerLayouts(layout);
  std::vector<PromptSpec> prompts;
  for (int i = 0; i < 6; ++i)
    prompts.push_back({"key" + std::to_string(i), "a person walks forward.", TaskKind::Key, {3, 9, 1}, uint64_t(i)});
  prompts.push_back({"t2m", "someone jumps.", TaskKind::T2M, {}});
  const auto results = run_generate(job, prompts);
  ASSERT_EQ(results.size(), prompts.size());
  int ended = 0;
  for (size_t i = 0; i + 1 < results.size(); ++i) {
    const SampleResult& r = results[i];
    if (!r.ended) continue;
    ++ended;
    EXPECT_TRUE(r.strict_ok) << r.answer << ": " << r.error;
    std::vector<std::vector<int64_t>> fields(1);
    std::string number;
    for (char c : r.answer + ";") {
      if (std::isdigit(static_cast<unsigned char>(c))) { number += c; continue; }
      if (!number.empty()) fields.back().push_back(std::stoll(number)), number.clear();
      if (c == ';') fields.emplace_back();
    }
    fields.pop_back();  // the ';' appended above
    ASSERT_GE(fields[0].size(), 1u) << r.answer;
    ASSERT_EQ(fields.size(), fields[0].size() + 2) << r.answer;
    std::vector<int64_t> joined = fields[1];
    for (size_t j = 0; j < fields[0].size(); ++j) {
      joined.push_back(fields[0][j]);
      joined.insert(joined.end(), fields[j + 2].begin(), fields[j + 2].end());
    }
    EXPECT_EQ(r.codes, joined) << r.answer;
    EXPECT_LE(int64_t(joined.size()), job.opts.max_codes);
    const Json j = Json::parse(read_file(r.dir + "/sample.json"));
    EXPECT_EQ(j.at("answer_order").as_string(), "keys_first");
    EXPECT_EQ(r.features, MotionGenerator(job).decoder().decode(r.codes).features);
  }
  EXPECT_GE(ended, 3);
  EXPECT_EQ(results.back().answer.find(';'), std::string::npos) << results.back().answer;
  EXPECT_EQ(Json::parse(read_file(results.back().dir + "/sample.json")).at("answer_order").as_string(), "time");

  test::TinyWorld bpe = test::make_tiny_world(tmp / "bpe", test::train_small_bpe(tmp / "bpe"), 16, 5);
  GenerateJob no_separator = test::tiny_job(bpe);
  no_separator.layouts = AnswerLayouts(layout);
  try {
    MotionGenerator g(no_separator);
    FAIL() << "a tokenizer without ';' accepted for keys_first answers";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("instruct.key_answer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(".model"), std::string::npos) << e.what();
  }
}

TEST(GenerateFiles, SameSeedSameSamplesOtherSeedOthers) {
  MG_REQUIRE_FIXTURES();
  test::TempDir tmp("gen-seed");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::llama_tokenizer_path(), 16, 8);
  GenerateJob job = test::tiny_job(w);
  job.opts.max_new_tokens = 12;
  job.opts.batch_size = 4;
  auto prompts = test::mixed_prompts(10);
  auto a = run_generate(job, prompts, false);
  job.opts.batch_size = 3;  // other batch boundaries: same answers (one seed per prompt)
  auto b = run_generate(job, prompts, false);
  job.seed = 8;
  auto c = run_generate(job, prompts, false);
  int64_t differ = 0;
  for (size_t i = 0; i < prompts.size(); ++i) {
    EXPECT_EQ(a[i].answer, b[i].answer) << i;
    differ += a[i].answer != c[i].answer;
  }
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace mg
