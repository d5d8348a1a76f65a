// The measurement of `evaluate` checked with stub answers whose outcome is known:
//   - answers that copy the ground-truth codes reproduce every condition, reach the VQ
//     floor exactly (same frames, same windows) and close the whole gap to it;
//   - answers that ignore the condition (the text-only answer for every prompt) close
//     none of it, and reproduce the condition only by chance;
//   - the evaluator rows: the text-only row of copied codes equals the VQ-VAE row exactly;
//   - report.html's samples: the ground truth beside the answers, condition frames and
//     codes marked where the prompt's condition lies.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <map>
#include <set>
#include <memory>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/random.h"
#include "tests/common/test_env.h"
#include "trainer/evaluate/condition_match.h"
#include "trainer/evaluate/evaluate.h"
#include "dataprep/motion/recovery.h"
#include "dataprep/motion/skeleton.h"
#include "trainer/evaluate/report.h"
#include "trainer/evaluator/evaluator_trainer.h"
#include "trainer/evaluator/text_motion_evaluator.h"
#include "trainer/vqvae/decode.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg {
namespace {

constexpr int kDim = 263;

VqvaeModelOptions tiny_vqvae() {
  VqvaeModelOptions o;
  o.nb_code = 16;
  o.code_dim = 8;
  o.width = 12;
  o.depth = 1;
  return o;
}

// Items whose ground truth is its own codes' decoding plus noise: the floor is not zero.
std::vector<EvalItem> make_items(const MotionDecoder& dec, int n) {
  std::vector<EvalItem> items;
  SplitMix64 rng(5);
  for (int i = 0; i < n; ++i) {
    EvalItem it;
    it.motion = i;
    for (int k = 0, L = 6 + int(rng.below(6)); k < L; ++k) it.codes.push_back(int64_t(rng.below(16)));
    it.captions = {"a person does motion " + std::to_string(i % 7) + ".", "someone moves " + std::to_string(i) + "."};
    for (const auto& c : it.captions) it.words.push_back(caption_words(c, ""));
    DecodedMotion d = dec.decode(it.codes);
    it.frames = d.frames;
    it.raw = d.features;
    for (float& v : it.raw) v += float(rng.uniform(-0.5, 0.5));
    it.features = it.raw;  // mean 0, std 1: normalized == raw
    items.push_back(std::move(it));
  }
  return items;
}

// Answers with the ground truth's codes, or for "ignore" the same made-up codes for every
// prompt of an item (the text-only answer stands for all).
class StubAnswers : public AnswerSource {
 public:
  StubAnswers(const std::vector<EvalItem>& items, bool ignore) : items_(items), ignore_(ignore) {}
  std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override {
    std::vector<Answer> out;
    for (const EvalPrompt& p : prompts) {
      std::vector<int64_t> codes = items_[p.item].codes;
      if (ignore_ || p.prompt.task == TaskKind::T2M)
        for (int64_t& c : codes) c = (c * 7 + 3) % 16;  // a different motion of the same length
      out.push_back({codes, true, ""});
      ++answered;
    }
    return out;
  }
  int64_t answered = 0;

 private:
  const std::vector<EvalItem>& items_;
  bool ignore_;
};

struct Fixture {
  test::TempDir dir{"evalm"};
  std::unique_ptr<MotionDecoder> decoder;
  std::vector<EvalItem> items;
  EvaluationInputs in;
  EvaluateOptions opts;
  InstructOptions instruct;

  explicit Fixture(int n) {
    torch::manual_seed(3);
    Vqvae model(kDim, tiny_vqvae());
    {
      torch::NoGradGuard no_grad;
      model->quantizer->codebook.normal_();  // distinct codes decode to distinct motions
    }
    save_reference_weights(model, dir / "vq.safetensors", {});
    decoder = std::make_unique<MotionDecoder>(dir / "vq.safetensors", tiny_vqvae(), std::vector<float>(kDim, 0.f),
                                              std::vector<float>(kDim, 1.f));
    items = make_items(*decoder, n);
    in.items = items;
    in.decoder = decoder.get();
    in.mean.assign(kDim, 0.f);
    in.std.assign(kDim, 1.f);
    in.max_codes = 12;
    opts.repeats = 3;
    opts.tasks = {"init", "last", "key"};
  }
};

TEST(EvaluateMeasurement, CopiedGroundTruthReachesTheFloorExactly) {
  Fixture f(10);
  StubAnswers stub(f.items, false);
  const EvaluateReport r = evaluate_answers(f.in, stub, f.opts, f.instruct);
  EXPECT_EQ(stub.answered, 3 * 10 * 4);
  ASSERT_EQ(r.tasks.size(), 3u);
  for (const TaskConsistency& t : r.tasks) {
    EXPECT_EQ(t.reproduced.mean, 1.0) << t.task;
    EXPECT_EQ(t.recon.mean, t.recon_vq.mean) << t.task;  // the same frames, the same windows
    EXPECT_EQ(t.vel.mean, t.vel_vq.mean) << t.task;
    EXPECT_GT(t.recon_text.mean, t.recon_vq.mean) << t.task;
    EXPECT_NEAR(t.gap_closed.mean, 1.0, 1e-12) << t.task;
    EXPECT_EQ(t.parse_failures, 0);
  }
  EXPECT_TRUE(r.rows.empty());
  EXPECT_FALSE(r.evaluator_note.empty());
}

TEST(EvaluateMeasurement, ReportSamplesPlayTheGroundTruthBesideTheAnswersWithTheConditionMarked) {
  Fixture f(6);
  StubAnswers stub(f.items, false);
  const EvaluateReport r = evaluate_answers(f.in, stub, f.opts, f.instruct);
  ASSERT_EQ(r.samples.size(), 3u * 3u);  // report_samples (3) items x the pose tasks
  for (size_t k = 0; k < r.samples.size(); ++k) {
    const SampleAnswer& s = r.samples[k];
    const EvalItem& item = f.items[k / 3];
    ASSERT_EQ(s.figures.size(), 3u);
    EXPECT_EQ(s.figures[0].label, "ground truth");
    EXPECT_EQ(s.figures[0].joints, recover_from_ric(item.raw.data(), item.frames, kDim)) << k;
    EXPECT_EQ(s.figures[1].frames, item.frames);  // the copied codes decode to the same length
    EXPECT_EQ(s.figures[0].contacts.size(), size_t(item.frames));
    EXPECT_TRUE(s.figures[2].condition_frames.empty());  // text-only: no condition
    // The ground-truth frames of the condition are frames the answer shows it at.
    const std::vector<int64_t>& truth = s.figures[0].condition_frames;
    const std::vector<int64_t>& shown = s.figures[1].condition_frames;
    ASSERT_FALSE(truth.empty()) << s.task;
    for (int64_t fr : truth) EXPECT_NE(std::find(shown.begin(), shown.end(), fr), shown.end()) << s.task << " " << fr;
    if (s.task == "init") { EXPECT_EQ(truth, (std::vector<int64_t>{0, 1, 2, 3})); }
    if (s.task == "last") { EXPECT_EQ(truth.back(), item.frames - 1); }
    if (s.task == "key") { EXPECT_EQ(truth.size(), 4 * s.condition.size()); }
  }
  const HtmlReport page = report_page(r, {&humanml3d_skeleton(), 20, {}});
  ASSERT_EQ(page.samples.size(), r.samples.size());
  for (const ReportSample& s : page.samples) {
    const size_t marked = size_t(std::count(s.condition_code.begin(), s.condition_code.end(), true));
    EXPECT_EQ(marked, s.condition.size()) << s.task;
    if (s.task == "init") { EXPECT_TRUE(s.condition_code.front()); }
    if (s.task == "last") { EXPECT_TRUE(s.condition_code.back()); }
  }
  EXPECT_EQ(page.tables.size(), 3u);  // generation (the evaluator's note), pose conditions, samples
  write_report(f.dir / "with_page", r, {&humanml3d_skeleton(), 20, {}});
  EXPECT_TRUE(std::filesystem::exists(f.dir / "with_page/report.html"));
}

TEST(EvaluateMeasurement, IgnoredConditionsCloseNothing) {
  Fixture f(10);
  StubAnswers stub(f.items, true);
  const EvaluateReport r = evaluate_answers(f.in, stub, f.opts, f.instruct);
  for (const TaskConsistency& t : r.tasks) {
    EXPECT_EQ(t.recon.mean, t.recon_text.mean) << t.task;
    EXPECT_EQ(t.gap_closed.mean, 0.0) << t.task;
    EXPECT_LT(t.reproduced.mean, 0.5) << t.task;
  }
}

// A random evaluator of the trained layout.
std::unique_ptr<TextMotionEvaluator> random_evaluator() {
  EvaluatorDims d;
  d.word_dim = 8, d.text_hidden = 8, d.movement_hidden = 8, d.movement_latent = 8, d.motion_hidden = 8, d.embedding = 8;
  torch::manual_seed(4);
  T2mEvaluator net(kDim, d);
  std::vector<std::string> words = {"sos", "eos", "unk", "a", "person", "does", "motion", "someone", "moves"};
  std::vector<float> vectors(words.size() * 8);
  SplitMix64 rng(9);
  for (float& v : vectors) v = float(rng.uniform(-1, 1));
  return std::make_unique<TextMotionEvaluator>(net, std::vector<float>(kDim, 0.f), std::vector<float>(kDim, 1.f),
                                               WordVectors(words, vectors, 8), torch::kCPU);
}

TEST(EvaluateMeasurement, EvaluatorRowsOfCopiedCodesEqualTheReconstructionRow) {
  Fixture f(40);
  const auto ev = random_evaluator();
  f.in.evaluator = ev.get();
  f.opts.mm_texts = 4;
  f.opts.mm_generations = 3;
  f.opts.mm_pairs = 2;
  f.opts.diversity_pairs = 20;
  StubAnswers stub(f.items, false);
  EvaluateReport r = evaluate_answers(f.in, stub, f.opts, f.instruct);
  std::map<std::string, MotionRow> rows;
  for (const auto& row : r.rows) rows[row.name] = row;
  ASSERT_EQ(rows.size(), 7u);
  // Copied codes for every pose task: their motions are the VQ-VAE's reconstruction.
  for (const char* name : {"Text + initial pose", "Text + last pose", "Text + key poses"})
    for (const char* m : {"FID", "R-Precision top-3", "MM-Dist", "Diversity"})
      EXPECT_EQ(rows.at(name).metrics.at(m).mean, rows.at("VQ-VAE reconstruction").metrics.at(m).mean) << name << m;
  EXPECT_GT(rows.at("Random codes").metrics.at("FID").mean, 0.0);
  EXPECT_TRUE(rows.at("Text-only").metrics.count("MultiModality"));
  EXPECT_FALSE(rows.at("Real motion").metrics.count("MultiModality"));
  // Every prompt answered once per repeat, plus MultiModality's 4 texts x 3 per task.
  EXPECT_EQ(stub.answered, 3 * 40 * 4 + 4 * 3 * 4);
}

// More MultiModality pairs than generations is refused before anything is generated.
TEST(EvaluateMeasurement, MultiModalityPairsBeyondTheGenerationsAreRefusedFirst) {
  Fixture f(40);
  const auto ev = random_evaluator();
  f.in.evaluator = ev.get();
  f.opts.mm_texts = 4;
  f.opts.mm_generations = 3;
  f.opts.mm_pairs = 5;
  StubAnswers stub(f.items, false);
  try {
    evaluate_answers(f.in, stub, f.opts, f.instruct);
    FAIL() << "accepted 5 pairs among 3 generations";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find("evaluate.mm_generations"), std::string::npos) << e.what();
  }
  EXPECT_EQ(stub.answered, 0);
}

// Preemption: a stop between two chunks leaves the finished repeats in the store; the
// next run answers only what is missing and writes the report of an uninterrupted run.
struct ResumeFixture : Fixture {
  std::unique_ptr<TextMotionEvaluator> ev = random_evaluator();
  ResumeFixture() : Fixture(40) {
    in.evaluator = ev.get();
    opts.mm_texts = 4;
    opts.mm_generations = 3;
    opts.mm_pairs = 2;
    opts.diversity_pairs = 20;
  }
  std::string report_json(const EvaluateReport& r, const std::string& name) {
    write_report(dir / name, r, {});
    return read_file(dir / name + "/report.json");
  }
};

TEST(EvaluateResume, AStoppedEvaluationContinuesToTheUninterruptedReport) {
  ResumeFixture f;
  StubAnswers whole(f.items, false);
  const std::string expected = f.report_json(evaluate_answers(f.in, whole, f.opts, f.instruct), "whole");
  const int64_t all = whole.answered;  // 3 repeats x 160 prompts + 4 tasks x 12

  const AnswerStore store(f.dir / "partial", "fp-1");
  EvaluateResume resume;
  resume.store = &store;
  int asked = 0;
  resume.stop = [&asked] { return ++asked == 5; };  // a repeat is 3 chunks: stop inside repeat 1
  StubAnswers first(f.items, false);
  EXPECT_TRUE(evaluate_answers(f.in, first, f.opts, f.instruct, resume).stopped);
  EXPECT_EQ(first.answered, 160 + 64);
  EXPECT_TRUE(std::filesystem::exists(store.path_of("repeat-000")));
  EXPECT_FALSE(std::filesystem::exists(store.path_of("repeat-001")));

  resume.stop = nullptr;
  StubAnswers second(f.items, false);
  const EvaluateReport r = evaluate_answers(f.in, second, f.opts, f.instruct, resume);
  ASSERT_FALSE(r.stopped);
  EXPECT_EQ(second.answered, all - 160);  // repeat 0 came from the store
  EXPECT_EQ(f.report_json(r, "resumed"), expected);

  // A third run finds every part: it answers nothing and still gives the same report.
  StubAnswers third(f.items, false);
  EXPECT_EQ(f.report_json(evaluate_answers(f.in, third, f.opts, f.instruct, resume), "third"), expected);
  EXPECT_EQ(third.answered, 0);
}

TEST(EvaluateResume, PartsOfOtherSettingsAreAnsweredAgain) {
  ResumeFixture f;
  EvaluateResume resume;
  const AnswerStore old_store(f.dir / "partial", "fp-old");
  resume.store = &old_store;
  StubAnswers ignoring(f.items, true);  // different answers under the old settings
  evaluate_answers(f.in, ignoring, f.opts, f.instruct, resume);

  const AnswerStore store(f.dir / "partial", "fp-new");
  resume.store = &store;
  StubAnswers copying(f.items, false);
  const std::string got = f.report_json(evaluate_answers(f.in, copying, f.opts, f.instruct, resume), "new");
  EXPECT_EQ(copying.answered, ignoring.answered);
  StubAnswers plain(f.items, false);
  EXPECT_EQ(got, f.report_json(evaluate_answers(f.in, plain, f.opts, f.instruct), "plain"));
}

TEST(EvaluateResume, ADamagedPartNamesItsFileAndField) {
  ResumeFixture f;
  const AnswerStore store(f.dir / "partial", "fp-1");
  EvaluateResume resume;
  resume.store = &store;
  StubAnswers stub(f.items, false);
  evaluate_answers(f.in, stub, f.opts, f.instruct, resume);
  const std::string path = store.path_of("repeat-001");
  std::string text = read_file(path);
  text.replace(text.find("\"codes\":["), 9, "\"codes\":[-");
  write_file_atomically(path, text);
  try {
    evaluate_answers(f.in, stub, f.opts, f.instruct, resume);
    FAIL() << "read a negative code";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("answers[0].codes"), std::string::npos) << m;
  }
}

TEST(ConditionMatch, AtItsPlace) {
  const std::vector<int64_t> a = {5, 6, 7, 8, 9};
  EXPECT_TRUE(reproduces_condition(TaskKind::Init, a, {5}, {}));
  EXPECT_FALSE(reproduces_condition(TaskKind::Init, a, {6}, {}));
  EXPECT_TRUE(reproduces_condition(TaskKind::Last, a, {9}, {}));
  EXPECT_FALSE(reproduces_condition(TaskKind::Last, a, {8}, {}));
  EXPECT_TRUE(reproduces_condition(TaskKind::Key, a, {5, 7, 9}, {}));
  EXPECT_FALSE(reproduces_condition(TaskKind::Key, a, {7, 5}, {}));  // order matters
  EXPECT_FALSE(reproduces_condition(TaskKind::Key, a, {5, 5}, {}));
  EXPECT_TRUE(reproduces_condition(TaskKind::Inbetween, a, {5, 9}, {}));
  EXPECT_FALSE(reproduces_condition(TaskKind::Inbetween, a, {5, 8}, {}));
  EXPECT_FALSE(reproduces_condition(TaskKind::Init, {}, {5}, {}));
  // predict gives the first codes as init does, inbetween_notext as inbetween.
  EXPECT_TRUE(reproduces_condition(TaskKind::Predict, a, {5, 6}, {}));
  EXPECT_FALSE(reproduces_condition(TaskKind::PredictNoText, a, {5, 7}, {}));
  EXPECT_TRUE(reproduces_condition(TaskKind::InbetweenNoText, a, {5, 9}, {}));
  EXPECT_THROW(reproduces_condition(TaskKind::M2T, a, a, {}), Error);
  // In-betweening as instruct.init_codes / last_codes divide the condition.
  EXPECT_TRUE(reproduces_condition(TaskKind::Inbetween, a, {5, 6, 9}, {2, 1}));
  EXPECT_FALSE(reproduces_condition(TaskKind::Inbetween, a, {5, 6, 9}, {1, 2}));  // would end 6, 9
  EXPECT_TRUE(reproduces_condition(TaskKind::Inbetween, a, {5, 8, 9}, {1, 2}));
}

// The tasks of our own (predict, the text-free ones): copied codes reach the floor as for
// the paper's, and the prompts without a caption carry none.
TEST(EvaluateMeasurement, OurPoseTasksOfCopiedCodesReachTheFloor) {
  Fixture f(10);
  f.opts.tasks = {"inbetween", "predict", "predict_notext", "inbetween_notext"};
  class Checking : public StubAnswers {
   public:
    explicit Checking(const std::vector<EvalItem>& items) : StubAnswers(items, false), truth_(items) {}
    std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override {
      for (const EvalPrompt& p : prompts) {
        EXPECT_EQ(p.prompt.text.empty(), !task_has_caption(p.prompt.task)) << task_name(p.prompt.task);
        if (condition_shape(p.prompt.task) == TaskKind::Init && p.prompt.task != TaskKind::Init) {
          const std::vector<int64_t>& codes = truth_[p.item].codes;
          const size_t n = p.prompt.condition.size();
          EXPECT_GE(n, 1u);
          EXPECT_LT(n, codes.size());
          EXPECT_TRUE(std::equal(p.prompt.condition.begin(), p.prompt.condition.end(), codes.begin()));
          prefix_lengths.insert(n);
        }
      }
      return StubAnswers::answer(prompts);
    }
    std::set<size_t> prefix_lengths;

   private:
    const std::vector<EvalItem>& truth_;
  };
  Checking stub(f.items);
  const EvaluateReport r = evaluate_answers(f.in, stub, f.opts, f.instruct);
  ASSERT_EQ(r.tasks.size(), 4u);
  for (const TaskConsistency& t : r.tasks) {
    EXPECT_EQ(t.reproduced.mean, 1.0) << t.task;
    EXPECT_EQ(t.recon.mean, t.recon_vq.mean) << t.task;
    EXPECT_GT(t.recon_text.mean, t.recon_vq.mean) << t.task;
    EXPECT_NEAR(t.gap_closed.mean, 1.0, 1e-12) << t.task;
    // The generated part of a prediction: copied codes are the floor there too.
    EXPECT_EQ(t.has_continuation, t.task == "predict" || t.task == "predict_notext") << t.task;
    if (t.has_continuation) {
      EXPECT_EQ(t.recon_rest.mean, t.recon_rest_vq.mean) << t.task;
      EXPECT_GT(t.recon_rest_text.mean, t.recon_rest_vq.mean) << t.task;
    }
  }
  const std::vector<ReportTable> tables = report_tables(r);
  EXPECT_TRUE(std::any_of(tables.begin(), tables.end(), [](const ReportTable& t) {
    return t.title == "Predicted continuations: the generated part" && t.rows.size() == 2;
  }));
  EXPECT_GE(stub.prefix_lengths.size(), 2u);  // the prefix is drawn, not fixed
  // Ignoring the condition closes none of the gap for them too.
  StubAnswers ignoring(f.items, true);
  for (const TaskConsistency& t : evaluate_answers(f.in, ignoring, f.opts, f.instruct).tasks)
    EXPECT_EQ(t.gap_closed.mean, 0.0) << t.task;
}

// m2t answered with the very caption the repeat describes the motion by: BLEU-1 and
// ROUGE-L are 1 and the captions retrieve their motions exactly as the references do;
// answered with another motion's caption, they do not.
class CaptionStub : public StubAnswers {
 public:
  CaptionStub(const std::vector<EvalItem>& items, int shift) : StubAnswers(items, false), truth_(items), shift_(shift) {}
  std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override {
    std::vector<Answer> out;
    for (const EvalPrompt& p : prompts) {
      if (p.prompt.task != TaskKind::M2T) {
        out.push_back(StubAnswers::answer({p})[0]);
        continue;
      }
      EXPECT_TRUE(p.prompt.text.empty());
      EXPECT_EQ(p.prompt.condition, truth_[p.item].codes);  // the motion to caption
      const EvalItem& other = truth_[(p.item + size_t(shift_)) % truth_.size()];
      out.push_back({p.prompt.condition, true, other.captions[std::min(p.caption, other.captions.size() - 1)]});
      ++captions;
    }
    return out;
  }
  int64_t captions = 0;

 private:
  const std::vector<EvalItem>& truth_;
  int shift_;
};

TEST(EvaluateCaptions, TheReferenceCaptionScoresAsTheReferences) {
  Fixture f(40);
  const auto ev = random_evaluator();
  f.in.evaluator = ev.get();
  f.opts.mm_texts = 0;
  f.opts.diversity_pairs = 20;
  f.opts.tasks = {"init", "m2t"};
  CaptionStub stub(f.items, 0);
  const EvaluateReport r = evaluate_answers(f.in, stub, f.opts, f.instruct);
  EXPECT_EQ(stub.captions, 3 * 40);
  EXPECT_EQ(stub.answered, 3 * 40 * 2);
  ASSERT_EQ(r.tasks.size(), 1u);  // m2t is not a pose task
  const CaptionEvaluation& c = r.captions;
  ASSERT_TRUE(c.measured);
  EXPECT_EQ(c.items, 40);
  EXPECT_EQ(c.parse_failures, 0);
  EXPECT_DOUBLE_EQ(c.metrics.at("BLEU-1").mean, 1.0);
  // (BLEU-4 stays below 1: the 3-word captions have no 4-gram, which nltk counts as a miss.)
  EXPECT_DOUBLE_EQ(c.metrics.at("ROUGE-L").mean, 1.0);
  EXPECT_GT(c.metrics.at("CIDEr").mean, 0.0);
  EXPECT_FALSE(c.metrics.count("Family match"));
  for (const char* m : {"R-Precision top-1", "R-Precision top-3", "MM-Dist"})
    EXPECT_EQ(c.metrics.at(m).mean, c.reference.at(m).mean) << m;
  ASSERT_EQ(c.samples.size(), 3u);
  EXPECT_EQ(c.samples[0].references, f.items[0].captions);

  CaptionStub shifted(f.items, 1);
  const CaptionEvaluation s = evaluate_answers(f.in, shifted, f.opts, f.instruct).captions;
  EXPECT_LT(s.metrics.at("BLEU-1").mean, 1.0);
  EXPECT_LT(s.metrics.at("BLEU-4").mean, c.metrics.at("BLEU-4").mean);
  EXPECT_LT(s.metrics.at("ROUGE-L").mean, 1.0);
  EXPECT_LT(s.metrics.at("CIDEr").mean, c.metrics.at("CIDEr").mean);
  EXPECT_EQ(s.reference.at("MM-Dist").mean, c.reference.at("MM-Dist").mean);  // the ceiling is the references'

  // report.json and report.md carry the captions.
  write_report(f.dir / "captions", r, {});
  const std::string json = read_file(f.dir / "captions/report.json");
  EXPECT_NE(json.find("\"captioning\""), std::string::npos);
  EXPECT_NE(read_file(f.dir / "captions/report.md").find("Motion-to-text captioning (m2t)"), std::string::npos);
}

// Greedy captions (generate.caption_temperature 0) are the same in every repeat: asked
// once, and scored in every repeat's pools to the report of asking them each time.
TEST(EvaluateCaptions, GreedyCaptionsAreAskedOnceAndScoredInEveryRepeat) {
  ResumeFixture f;
  f.opts.tasks = {"init", "m2t"};
  class FirstCaption : public CaptionStub {
   public:
    using CaptionStub::CaptionStub;
    std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override {
      std::vector<EvalPrompt> first = prompts;
      for (EvalPrompt& p : first) p.caption = 0;  // what a deterministic model says, whatever the repeat
      return CaptionStub::answer(first);
    }
  };
  FirstCaption each(f.items, 1), once(f.items, 1);
  const std::string expected = f.report_json(evaluate_answers(f.in, each, f.opts, f.instruct), "each");
  EXPECT_EQ(each.captions, 3 * 40);
  f.in.greedy_captions = true;
  EXPECT_EQ(f.report_json(evaluate_answers(f.in, once, f.opts, f.instruct), "once"), expected);
  EXPECT_EQ(once.captions, 40);
  EXPECT_EQ(once.answered, 3 * 40 * 2 + 4 * 3 * 2);  // the repeats' t2m and init, MultiModality
  EXPECT_NE(read_file(f.dir / "once/report.md").find("captioned once (decoded greedily"), std::string::npos);
  EXPECT_NE(read_file(f.dir / "each/report.md").find("captioned once per repeat"), std::string::npos);
}

TEST(EvaluateCaptions, FamilyMatchCountsTheCaptionsNamingTheMotionsFamily) {
  Fixture f(12);
  const std::vector<std::string> kinds = {"a person walks forward slowly.", "someone jumps in place twice.",
                                          "a person waves with the left hand once."};
  for (size_t i = 0; i < f.items.size(); ++i) f.items[i].captions = {kinds[i % 3]};
  f.in.items = f.items;
  f.in.caption_families = true;
  f.opts.tasks = {"m2t"};
  f.opts.repeats = 1;
  CaptionStub same(f.items, 3), other(f.items, 1);  // 3 apart: the same family, other words never
  EXPECT_DOUBLE_EQ(evaluate_answers(f.in, same, f.opts, f.instruct).captions.metrics.at("Family match").mean, 1.0);
  const CaptionEvaluation c = evaluate_answers(f.in, other, f.opts, f.instruct).captions;
  EXPECT_DOUBLE_EQ(c.metrics.at("Family match").mean, 0.0);
  ASSERT_FALSE(c.samples.empty());
  EXPECT_EQ(c.samples[0].family, "jump");
  EXPECT_EQ(c.samples[0].truth_family, "walk");
}

}  // namespace
}  // namespace mg
