// train_tokenizer: a small SentencePiece BPE model for runs that cannot ship LLaMA's
// tokenizer (the demo). Settings mirror LLaMA's model where they matter to the
// instruction data: BPE, identity normalizer, dummy prefix, digits split one per token,
// byte fallback, ids 0 <unk> / 1 <s> / 2 </s>, no pad.
#include <sentencepiece_trainer.h>

#include <string>
#include <unordered_map>

#include "dataprep/core/atomic_file.h"
#include "dataprep/core/error.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg {
namespace {

// Feeds the sentences to the trainer from memory (no temporary corpus file).
class VectorSentences : public sentencepiece::SentenceIterator {
 public:
  explicit VectorSentences(const std::vector<std::string>& s) : s_(s) {}
  bool done() const override { return i_ >= s_.size(); }
  void Next() override { ++i_; }
  const std::string& value() const override { return s_[i_]; }
  sentencepiece::util::Status status() const override { return {}; }

 private:
  const std::vector<std::string>& s_;
  size_t i_ = 0;
};

std::unordered_map<std::string, std::string> trainer_args(const TokenizerTrainOptions& o) {
  auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  return {
      {"model_type", "bpe"},
      {"vocab_size", std::to_string(o.vocab_size)},
      // A small corpus may not support vocab_size merges; take what it supports.
      {"hard_vocab_limit", "false"},
      {"split_digits", flag(o.split_digits)},
      {"byte_fallback", flag(o.byte_fallback)},
      {"character_coverage", "1.0"},
      {"normalization_rule_name", "identity"},
      {"add_dummy_prefix", "true"},
      {"remove_extra_whitespaces", "false"},
      {"unk_id", "0"}, {"bos_id", "1"}, {"eos_id", "2"}, {"pad_id", "-1"},
      // Determinism: one thread, every sentence, no shuffling.
      {"num_threads", "1"},
      {"input_sentence_size", "0"},
      {"shuffle_input_sentence", "false"},
      {"minloglevel", "2"},
  };
}

}  // namespace

void train_tokenizer(const std::vector<std::string>& sentences, const std::string& model_prefix,
                     const TokenizerTrainOptions& options) {
  const std::string path = model_prefix + ".model";
  if (sentences.empty())
    throw bad_input("no sentences to train a tokenizer on").file(path);
  if (options.vocab_size < 1)
    throw bad_input("vocab_size must be positive").file(path).field("vocab_size");
  VectorSentences it(sentences);
  std::string proto;
  const auto status = sentencepiece::SentencePieceTrainer::Train(trainer_args(options), &it, &proto);
  if (!status.ok())
    throw bad_input("SentencePiece training failed: " + status.ToString())
        .file(path)
        .hint("a BPE model with byte fallback needs vocab_size above 259 + the distinct "
              "characters of the corpus");
  write_file_atomically(path, proto);
}

}  // namespace mg
