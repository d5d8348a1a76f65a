#include "trainer/finetune/finetune_setup.h"

#include <filesystem>

#include "core/error.h"
#include "core/file_digest_cache.h"
#include "core/sha256.h"
#include "trainer/finetune/micro_batch.h"
#include "trainer/training/step_sampler.h"
#include "trainer/llama/llama_model.h"

namespace mg {

namespace fs = std::filesystem;

namespace {

void require_file(const std::string& path, const std::string& field, const std::string& hint) {
  if (!fs::is_regular_file(path)) throw bad_input("file not found").file(path).field(field).hint(hint);
}

// The instructions must come from the base model's tokenizer: same file hash, and
// every token id inside the model's vocabulary.
void check_tokenizer(const FinetuneJob& job, const InstructionsFile& header, const LlamaConfig& c) {
  const std::string sha = cached_sha256_file(job.tokenizer_path);
  if (header.tokenizer_sha256 != sha)
    throw bad_input("made with a different tokenizer than the base model's (" +
                    header.tokenizer_sha256.substr(0, 12) + " vs " + job.tokenizer_path + " " +
                    sha.substr(0, 12) + ")")
        .file(job.instructions_path).field("tokenizer_sha256")
        .hint("re-run `motiongpt instruct` with instruct.tokenizer = the base model's tokenizer.model");
  if (header.vocab_size > c.vocab_size)
    throw bad_input("vocabulary of " + std::to_string(header.vocab_size) +
                    " tokens is larger than the model's " + std::to_string(c.vocab_size))
        .file(job.instructions_path).field("vocab_size");
}

const InstructionSplit& nonempty_split(const InstructionsFile& f, const std::string& name,
                                       const std::string& path, const std::string& field) {
  auto it = f.splits.find(name);
  if (it == f.splits.end()) throw bad_input("has no split '" + name + "'").file(path).field(field);
  if (it->second.examples() == 0)
    throw bad_input("split '" + name + "' is empty").file(path).field(field)
        .hint("check the instruct stage's inputs (codes.h5 splits)");
  return it->second;
}

void check_token_ids(const InstructionSplit& s, int64_t vocab, const std::string& path,
                     const std::string& split) {
  for (size_t i = 0; i < s.tokens.size(); ++i)
    if (s.tokens[i] < 0 || s.tokens[i] >= vocab)
      throw bad_input("token id " + std::to_string(s.tokens[i]) + " outside the model's vocabulary")
          .file(path).field(split + "/tokens").row(int64_t(i));
}

}  // namespace

FinetuneInputs load_finetune_inputs(const FinetuneJob& job, int world_size) {
  const FinetuneOptions& o = job.options;
  FinetuneInputs in;
  in.accumulation = accumulation_steps_for(o.global_batch, o.micro_batch, world_size);
  require_file(job.model_dir + "/config.json", "model.dir", "point model.dir at a Hugging Face LLaMA folder");
  require_file(job.tokenizer_path, "model.tokenizer", "the base model's tokenizer.model is needed to check the data");
  require_file(job.instructions_path, "finetune.instructions", "run `motiongpt instruct` first");
  const LlamaConfig config = read_llama_config(job.model_dir);
  check_tokenizer(job, read_instructions_header(job.instructions_path), config);
  if (o.answer_noise > 0 || o.key_list_weight > 1)
    in.answers = answer_training(job.tokenizer_path, o.answer_noise, o.key_list_weight, job.clean_run_keys);
  in.data = read_instructions(job.instructions_path);
  check_token_ids(nonempty_split(in.data, o.train_split, job.instructions_path, "finetune.train_split"),
                  config.vocab_size, job.instructions_path, o.train_split);
  if (o.val_every > 0)
    check_token_ids(nonempty_split(in.data, o.val_split, job.instructions_path, "finetune.val_split"),
                    config.vocab_size, job.instructions_path, o.val_split);
  in.llama = load_llama(job.model_dir, job.model, &job.lora, job.device);
  in.llama.model->set_activation_checkpointing(o.activation_checkpointing);
  return in;
}

std::string checkpoints_dir(const std::string& output_dir) { return output_dir + "/checkpoints"; }

}  // namespace mg
