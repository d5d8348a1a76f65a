#pragma once
// instructions.h5 (written by `instruct`, read by finetune / evaluate). Version 1:
//   attrs  format="motiongpt.instructions", version=1, tokenizer_sha256,
//          template_version, seed, max_seq_len, codes_sha256, motions_sha256,
//          bos_id, eos_id, vocab_size, config
//   /<split>/tokens      (sumL) int32   [BOS] prompt answer [EOS]
//   /<split>/offsets     (N+1) int64
//   /<split>/prompt_len  (N) int32      tokens before the response (BOS included)
//   /<split>/task        (N) uint8      0 t2m, 1 init, 2 last, 3 key, 4 inbetween
//   /<split>/motion      (N) int32      index into codes.h5 /ids
//   /<split>/caption     (N) int32      index into motions.h5 /captions
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mg {

enum class TaskKind : uint8_t { T2M = 0, Init = 1, Last = 2, Key = 3, Inbetween = 4 };
const char* task_name(TaskKind t);            // "t2m", "init", "last", "key", "inbetween"
TaskKind parse_task(const std::string& name); // throws mg::Error (BadInput)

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
