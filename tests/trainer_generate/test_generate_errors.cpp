// Bad input to `generate`, each an mg::Error (BadInput, exit 2) that names what is
// wrong: an adapter of another base model, condition codes outside the codebook (prompt,
// prompt file), empty or malformed prompt files (with the line), a BVH with an unknown
// skeleton, a condition frame outside the clip, sample files report.html can not read
// back. Each has a positive control beside it.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"
#include "tests/trainer_generate/generate_test_util.h"
#include "trainer/generate/generate_report.h"
#include "trainer/generate/pose_condition.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/peft_adapter.h"

namespace mg {
namespace {

// Runs f, expects an mg::Error of kind BadInput whose text contains every `needle`.
template <class F>
void expect_bad_input(F f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    EXPECT_EQ(e.exit_code(), 2);
    for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

class GenerateErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (test::fixtures_dir().empty()) return;
    tmp_ = new test::TempDir("gen-errors");
    world_ = new test::TinyWorld(test::make_tiny_world(tmp_->path(), test::llama_tokenizer_path(), 16, 4));
  }
  static void TearDownTestSuite() {
    delete world_;
    delete tmp_;
  }
  void SetUp() override {
    MG_REQUIRE_FIXTURES();
    job_ = test::tiny_job(*world_);
    job_.opts.max_new_tokens = 4;
    job_.opts.render = false;
  }
  MotionEncoderSetup encoder() const {
    return {world_->vqvae, world_->vq, world_->mean, world_->std, "humanml3d", "cpu"};
  }
  // A LoRA adapter saved from a random LLaMA with this vocabulary and `hidden`.
  std::string adapter_of(int64_t hidden, const std::string& name) const {
    const std::string dir = tmp_->path() + "/" + name;
    make_dirs(dir + "/base");
    write_random_llama(dir + "/base", test::tiny_llama_config(world_->config.vocab_size, hidden), 9, DType::F32);
    LoraOptions lora;
    lora.rank = 2;
    ModelOptions mo;
    mo.compute_dtype = "float32";
    LoadedLlama m = load_llama(dir + "/base", mo, &lora);
    save_peft_adapter(dir + "/adapter", *m.model, lora, dir + "/base");
    return dir + "/adapter";
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = tmp_->path() + "/" + name;
    write_file_atomically(p, text);
    return p;
  }

  static test::TempDir* tmp_;
  static test::TinyWorld* world_;
  GenerateJob job_;
  const std::vector<PromptSpec> one_ = {{"one", "a person walks.", TaskKind::T2M, {}}};
};
test::TempDir* GenerateErrors::tmp_ = nullptr;
test::TinyWorld* GenerateErrors::world_ = nullptr;

TEST_F(GenerateErrors, AdapterOfAnotherBaseModel) {
  job_.adapter = adapter_of(16, "same");
  EXPECT_EQ(run_generate(job_, one_, false).size(), 1u);  // same shapes: loads
  job_.adapter = adapter_of(24, "other");                 // hidden 24 vs the base's 16
  expect_bad_input([&] { run_generate(job_, one_, false); }, {job_.adapter});
}

TEST_F(GenerateErrors, TokenizerOfAnotherModel) {
  job_.model.tokenizer = test::train_small_bpe(tmp_->path());
  expect_bad_input([&] { run_generate(job_, one_, false); }, {"bpe.model", "32000"});
}

TEST_F(GenerateErrors, ConditionCodesOutsideTheCodebook) {
  for (int64_t bad : {int64_t(test::kTinyCodebook), int64_t(-1)}) {
    std::vector<PromptSpec> p = {{"cond", "a person walks.", TaskKind::Init, {5, bad}}};
    expect_bad_input([&] { run_generate(job_, p, false); }, {"cond", std::to_string(bad), "300"});
  }
  std::vector<PromptSpec> none = {{"nocodes", "a person walks.", TaskKind::Key, {}}};
  expect_bad_input([&] { run_generate(job_, none, false); }, {"nocodes", "condition"});
  expect_bad_input([&] { run_generate(job_, {}, false); }, {"no prompts"});
}

TEST_F(GenerateErrors, PromptFiles) {
  const std::string good = write("good.jsonl",
                                 "{\"text\": \"a person walks.\"}\n\n"
                                 "{\"text\": \"jumps\", \"task\": \"init\", \"codes\": [5, 299], \"name\": \"j\"}\n"
                                 "{\"text\": \"kicks\", \"task\": \"key\", \"codes\": \"7,8\"}\n");
  auto p = read_prompt_file(good, test::kTinyCodebook);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].task, TaskKind::T2M);
  EXPECT_EQ(p[1].name, "j");
  EXPECT_EQ(p[1].condition, (std::vector<int64_t>{5, 299}));
  EXPECT_EQ(p[2].condition, (std::vector<int64_t>{7, 8}));
  EXPECT_NE(p[0].name, p[2].name);

  const std::string empty = write("empty.jsonl", "");
  expect_bad_input([&] { read_prompt_file(empty, 300); }, {empty, "no prompts"});
  const std::string blank = write("blank.jsonl", "\n   \n\t\n");
  expect_bad_input([&] { read_prompt_file(blank, 300); }, {blank, "no prompts"});
  expect_bad_input([&] { read_prompt_file(tmp_->path() + "/missing.jsonl", 300); }, {"missing.jsonl"});

  const std::string ok = "{\"text\": \"a person walks.\"}\n";
  const std::pair<std::string, std::string> bad_third_line[] = {
      {"{\"text\": \"x\", \"task\": \"init\", \"codes\": [5, 300]}", "300"},
      {"{\"text\": \"x\", \"task\": \"init\", \"codes\": \"5,300\"}", "300"},
      {"{\"text\": \"x\", \"task\": \"dance\"}", "dance"},
      {"{\"text\": ", ""},
      {"{\"task\": \"t2m\"}", "text"},
      {"{\"text\": \"a person walks.\", \"name\": \"prompt1\"}", "duplicate"},
  };
  for (const auto& [line, what] : bad_third_line) {
    const std::string f = write("bad.jsonl", ok + "\n" + line + "\n" + ok);
    expect_bad_input([&] { read_prompt_file(f, 300); }, {f, "line 3", what});
  }
}

TEST_F(GenerateErrors, MotionFileConditions) {
  // Positive controls: features (T, 263), joints (T, 22, 3) and a CMU BVH all encode.
  std::vector<int64_t> shape;
  read_npy_f32(test::fixture("humanml3d/new_joint_vecs/012314.npy"), &shape);
  auto codes = encode_motion_file(test::fixture("humanml3d/new_joint_vecs/012314.npy"), encoder());
  EXPECT_EQ(int64_t(codes.size()), shape[0] / 4);
  for (int64_t c : codes) EXPECT_TRUE(c >= 0 && c < test::kTinyCodebook);
  auto from_joints = encode_motion_file(test::fixture("humanml3d/new_joints/012314.npy"), encoder());
  EXPECT_FALSE(from_joints.empty());
  auto from_bvh = encode_motion_file(test::fixture("bvh/cmu_131_01.bvh"), encoder());
  EXPECT_FALSE(from_bvh.empty());

  // Frames pick the codes of their windows, deduplicated, in temporal order.
  ASSERT_GE(codes.size(), 3u);
  EXPECT_EQ(codes_at_frames(codes, {9, 0, 1, 4}, 4, "clip"), (std::vector<int64_t>{codes[0], codes[1], codes[2]}));
  const int64_t covered = int64_t(codes.size()) * 4;
  expect_bad_input([&] { codes_at_frames(codes, {0, covered}, 4, "clip.npy"); },
                   {"clip.npy", "frames", std::to_string(covered)});
  expect_bad_input([&] { codes_at_frames(codes, {-1}, 4, "clip.npy"); }, {"-1"});
  expect_bad_input([&] { codes_at_frames(codes, {}, 4, "clip.npy"); }, {"clip.npy"});

  // A BVH whose joints match no known profile.
  const std::string robot = write("robot.bvh",
      "HIERARCHY\nROOT Base\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Arm\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames: 8\nFrame Time: 0.05\n" +
      [] { std::string s; for (int i = 0; i < 8; ++i) s += "0 0 0 0 0 0 0 0 0\n"; return s; }());
  expect_bad_input([&] { encode_motion_file(robot, encoder()); }, {robot});
  // Wrong shapes, unknown extensions, too short a clip.
  const std::string wrong = tmp_->path() + "/wrong.npy";
  std::vector<float> five(10 * 5, 0.f);
  write_npy_f32(wrong, five.data(), {10, 5});
  expect_bad_input([&] { encode_motion_file(wrong, encoder()); }, {wrong, "shape"});
  expect_bad_input([&] { encode_motion_file(write("clip.txt", "1 2 3\n"), encoder()); }, {"clip.txt"});
  const std::string short_clip = tmp_->path() + "/short.npy";
  std::vector<float> three(3 * 263, 0.f);
  write_npy_f32(short_clip, three.data(), {3, 263});
  expect_bad_input([&] { encode_motion_file(short_clip, encoder()); }, {short_clip, "shorter"});
}

// report.html reads each sample back from its folder: a damaged sample.json or a
// joints.npy of another shape names the file, and nothing is written.
TEST(GenerateReport, ASampleItCanNotReadBackNamesTheFile) {
  test::TempDir dir("gen-report");
  const std::string sample = dir / "s";
  make_dirs(sample);
  const Skeleton& sk = humanml3d_skeleton();
  std::vector<float> joints(8 * 22 * 3, 0.5f), features(8 * 263, 0.0f);
  write_npy_f32(sample + "/joints.npy", joints.data(), {8, 22, 3});
  write_npy_f32(sample + "/features.npy", features.data(), {8, 263});
  write_file_atomically(sample + "/sample.json",
                        "{\"name\": \"s\", \"task\": \"t2m\", \"text\": \"a person walks.\", \"parsed\": true, "
                        "\"error\": \"\", \"codes\": [3, 4], \"condition\": [], \"condition_frames\": [], \"frames\": 8}");
  Json entry = Json::object();
  entry["dir"] = sample;
  const std::string page = dir / "report.html";
  write_generate_report(page, {entry}, sk, 20, {});  // the positive control
  EXPECT_TRUE(std::filesystem::exists(page));
  std::filesystem::remove(page);

  write_npy_f32(sample + "/joints.npy", joints.data(), {8, 66});
  expect_bad_input([&] { write_generate_report(page, {entry}, sk, 20, {}); }, {sample + "/joints.npy", "(frames, 22, 3)"});
  EXPECT_FALSE(std::filesystem::exists(page));

  write_npy_f32(sample + "/joints.npy", joints.data(), {8, 22, 3});
  write_file_atomically(sample + "/sample.json", "{\"name\": \"s\", \"task\": \"t2m\"}");
  expect_bad_input([&] { write_generate_report(page, {entry}, sk, 20, {}); }, {sample + "/sample.json", "text"});
  EXPECT_FALSE(std::filesystem::exists(page));
}

}  // namespace
}  // namespace mg
