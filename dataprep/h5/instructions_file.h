#pragma once
// instructions.h5 (written by `instruct`, read by finetune / evaluate). Version 1:
//   attrs  format="motiongpt.instructions", version=1, tokenizer_sha256,
//          template_version, seed, max_seq_len, codes_sha256, motions_sha256,
//          bos_id, eos_id, vocab_size, config, motiongpt_version (the build that
//          wrote it, core/build_info.h)
//   /<split>/tokens      (sumL) int32   [BOS] prompt answer [EOS]
//   /<split>/offsets     (N+1) int64
//   /<split>/prompt_len  (N) int32      tokens before the response (BOS included)
//   /<split>/task        (N) uint8      0 t2m, 1 init, 2 last, 3 key, 4 inbetween
//   /<split>/motion      (N) int32      index into codes.h5 /ids
//   /<split>/caption     (N) int32      index into motions.h5 /captions
//
// Meaning (docs/method.md#instruction-data; builder in dataprep/instruct/; layout
// docs/formats.md#instructionsh5):
//   - tokens of example i are tokens[offsets[i] : offsets[i+1]] =
//     [bos_id] + encode(prompt + answer) + [eos_id]; the answer is the caption's codes
//     as comma-separated decimals. No example is longer than max_seq_len (longer ones
//     are dropped and counted in <stem>.stats.json, never cut).
//   - prompt_len = len([BOS] + encode(prompt)): tokens[offsets[i] : offsets[i]+prompt_len]
//     is exactly what generation feeds the model. Mask those to train on answer + EOS
//     only (paper Eq. 4); the reference trains on everything. Should the tokenizer
//     merge a token across the prompt/answer boundary (not with LLaMA's), prompt_len is
//     the common prefix and the stats count it.
//   - Groups: the splits listed in instruct.splits, by default train and val. A test
//     group (opt-in) holds evaluation prompts; the reference never trains on test.
//   - Within a group: code sequences in codes.h5 /splits order, then captions, then
//     tasks in TaskKind order. Every random choice derives from `seed`.
//   - Readers check format, version, shapes, BOS/EOS framing, prompt_len and vocabulary
//     range, and throw mg::Error naming the file and dataset.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mg {

// The tasks (docs/method.md#tasks-and-conditions). The paper's four (t2m, init, last,
// key), ours with a caption (inbetween: initial + last codes; predict: the first part of
// the codes), ours without one (predict_notext, inbetween_notext), and m2t: the motion's
// codes in, a caption out. The numbers are stored in instructions.h5: append only.
enum class TaskKind : uint8_t {
  T2M = 0, Init = 1, Last = 2, Key = 3, Inbetween = 4,
  M2T = 5, Predict = 6, PredictNoText = 7, InbetweenNoText = 8
};
inline constexpr int kTaskCount = 9;
const char* task_name(TaskKind t);            // "t2m", "init", ..., "inbetween_notext"
TaskKind parse_task(const std::string& name); // throws mg::Error (BadInput)
// Whether the prompt holds a caption (all but m2t and the *_notext tasks).
bool task_has_caption(TaskKind t);
// Whether the answer is a caption (m2t) instead of motion codes.
inline bool task_answers_text(TaskKind t) { return t == TaskKind::M2T; }
// The pose task whose condition a task's condition is placed like: predict and
// predict_notext give the first codes as init does, inbetween_notext as inbetween; every
// other task is its own (m2t's condition is the whole motion).
TaskKind condition_shape(TaskKind t);

struct InstructionSplit {
  std::vector<int32_t> tokens;
  std::vector<int64_t> offsets;   // (N+1)
  std::vector<int32_t> prompt_len;
  std::vector<uint8_t> task;
  std::vector<int32_t> motion, caption;
  int64_t examples() const { return int64_t(prompt_len.size()); }
  int64_t length(int64_t i) const { return offsets[i + 1] - offsets[i]; }
};

struct InstructionsFile {
  std::string tokenizer_sha256, codes_sha256, motions_sha256, config_yaml;
  int template_version = 1;
  int64_t seed = 0;
  int max_seq_len = 512;
  int bos_id = 1, eos_id = 2, vocab_size = 32000;
  std::map<std::string, InstructionSplit> splits;   // "train", "val", "test"
};

void write_instructions(const std::string& path, const InstructionsFile& f);  // atomic
InstructionsFile read_instructions(const std::string& path);                  // validates
// Reads only the header attributes (cheap check of tokenizer hash before compute).
InstructionsFile read_instructions_header(const std::string& path);

}  // namespace mg
