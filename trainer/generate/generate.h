#pragma once
// `generate`: prompts (text, task, pose condition) -> motion codes from the fine-tuned
// LLaMA -> features -> joints -> files people open. Per sample, in <output>/<name>/:
//   codes.npy (L) int64, features.npy (4L, D) float32 (HumanML3D-compatible, not
//   normalized), joints.npy (4L, J, 3) float32 metres, motion.bvh, motion.gif,
//   strip.png, sample.json (prompt, answer text, parse status, condition frames); an m2t
//   sample (a motion's codes in, its caption out) has the files of the motion captioned
//   and caption.txt.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dataprep/h5/instructions_file.h"
#include "dataprep/instruct/answer_layout.h"
#include "dataprep/instruct/conditions.h"
#include "trainer/generate/generate_options.h"
#include "trainer/llama/lora_options.h"
#include "trainer/llama/model_options.h"
#include "trainer/vqvae/vqvae_options.h"

namespace mg {

struct PromptSpec {
  std::string name;                 // output folder name (unique)
  std::string text;                 // the motion description
  TaskKind task = TaskKind::T2M;
  std::vector<int64_t> condition;   // condition codes (empty for t2m)
  // The prompt's sampling stream is seed_for(job seed, {seed_key}): its answer depends on
  // what it is (an item, a repeat), never on its batch, position or rank.
  uint64_t seed_key = 0;
};

struct GenerateJob {
  ModelOptions model;               // base LLaMA + tokenizer
  std::string adapter;              // PEFT adapter folder ("" = base model only)
  std::string vqvae_weights;
  VqvaeModelOptions vqvae;
  std::vector<float> mean, std;     // VQ-VAE normalization (motions.h5)
  std::string skeleton = "humanml3d";
  double fps = 20;
  GenerateOptions opts;
  // How each task's answers list their codes (instruct.reversed_tasks, key_answer): the
  // parser turns them back into time order before anything else sees them.
  AnswerLayouts layouts;
  ConditionSplit split;             // instruct.init_codes / last_codes (in-betweening's marks)
  uint64_t seed = 1234;
  std::string device = "cpu";
  std::string output_dir;
};

struct SampleResult {
  PromptSpec prompt;
  std::string answer;               // decoded answer text (m2t: the caption)
  std::vector<int64_t> codes;       // parsed codes in time order (lenient fallback when
                                    // strict failed); m2t: the motion captioned
  bool strict_ok = false;
  bool ended = false;               // EOS produced
  std::string error;                // strict parse failure reason
  int64_t candidate = 0;            // which sampled candidate this is (key prompts with
  int64_t candidates = 1;           // generate.key_candidates > 1), of how many
  std::vector<float> features;      // (4L, D) de-normalized; empty without codes or decoding
  std::vector<float> joints;        // (4L, J, 3)
  std::string dir;                  // where its files are
};

class LlamaModel;
class MotionDecoder;

// Whether generate() decodes the kept answers into features and joints, or leaves that to
// a caller that decodes the codes itself (evaluate, which also decodes stored answers).
enum class Decoding { motions, codes_only };

// The fine-tuned model ready to answer prompts: tokenizer, LLaMA + adapter, the code
// grammar and the VQ-VAE decoder, loaded once.
class MotionGenerator {
 public:
  // Loads job.model.dir with job.adapter; mg::Error (BadInput) naming the file on problems.
  explicit MotionGenerator(const GenerateJob& job);
  // Answers with `model` as it is (e.g. the model being fine-tuned); job.adapter unused.
  MotionGenerator(const GenerateJob& job, std::shared_ptr<LlamaModel> model);
  ~MotionGenerator();

  // Validates every prompt first (condition codes < codebook size, non-empty text, unique
  // names; mg::Error BadInput otherwise), then generates opts.batch_size at a time with
  // continuous batching and decodes the answers; a key prompt is answered
  // opts.key_candidates times and the best kept (key_candidates.h). Writes no files.
  std::vector<SampleResult> generate(const std::vector<PromptSpec>& prompts,
                                     Decoding decoding = Decoding::motions) const;
  const MotionDecoder& decoder() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// MotionGenerator(job).generate(prompts), then each sample's files when write_files.
std::vector<SampleResult> run_generate(const GenerateJob& job, const std::vector<PromptSpec>& prompts,
                                       bool write_files = true);

// Reads a JSON-lines prompt file: one object per line with "text" (none for the tasks
// without a caption: m2t, predict_notext, inbetween_notext), optional "task" (any task
// name, t2m by default), "codes" (list or "12,5" string: the condition, or for m2t the
// motion to caption), "name". Blank lines are skipped; an empty file or a bad line is an
// mg::Error naming the file and line.
std::vector<PromptSpec> read_prompt_file(const std::string& path, int64_t codebook_size);

}  // namespace mg
