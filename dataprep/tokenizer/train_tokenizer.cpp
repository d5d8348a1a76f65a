// train_tokenizer: a small SentencePiece BPE model for runs that cannot ship LLaMA's
// tokenizer (the demo). Settings mirror LLaMA's model where they matter to the
// instruction data: BPE, identity normalizer, dummy prefix, digits split one per token,
// byte fallback, ids 0 <unk> / 1 <s> / 2 </s>, no pad.
#include <string>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/tokenizer/model_proto.h"
#include "dataprep/tokenizer/spm_library.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg {
namespace {

// SentencePiece reads its user-defined symbols as one comma-separated flag, so a whole
// piece holding a comma (",40") is trained with this private-use character in the
// comma's place, in the symbols and in every sentence, and the model's pieces are then
// renamed back: the same model as if commas could be passed.
const std::string kCommaStandIn = "\xee\x80\x80";  // U+E000

bool any_comma(const std::vector<std::string>& pieces) {
  for (const auto& p : pieces)
    if (p.find(',') != std::string::npos) return true;
  return false;
}

std::string with_stand_in(const std::string& text) {
  std::string out;
  for (char c : text) out += c == ',' ? kCommaStandIn : std::string(1, c);
  return out;
}

std::unordered_map<std::string, std::string> trainer_args(const TokenizerTrainOptions& o) {
  auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  std::string symbols;
  for (const auto& p : o.whole_pieces) symbols += (symbols.empty() ? "" : ",") + with_stand_in(p);
  std::unordered_map<std::string, std::string> args = {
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
  if (!symbols.empty()) args["user_defined_symbols"] = symbols;
  return args;
}

}  // namespace

std::vector<std::string> code_pieces(int64_t codebook_size) {
  std::vector<std::string> pieces;
  for (int64_t c = 0; c < codebook_size; ++c) {
    pieces.push_back(std::to_string(c));
    pieces.push_back("," + std::to_string(c));
  }
  return pieces;
}

void train_tokenizer(const std::vector<std::string>& sentences, const std::string& model_prefix,
                     const TokenizerTrainOptions& options) {
  const std::string path = model_prefix + ".model";
  if (sentences.empty())
    throw bad_input("no sentences to train a tokenizer on").file(path);
  if (options.vocab_size < 1)
    throw bad_input("vocab_size must be positive").file(path).field("vocab_size");
  // Sentences stream from memory (no temporary corpus file).
  std::vector<std::string> args;
  for (const auto& [k, v] : trainer_args(options)) args.push_back(k + "=" + v);
  std::vector<const char*> argv, sents;
  for (const auto& a : args) argv.push_back(a.c_str());
  const bool stand_in = any_comma(options.whole_pieces);
  std::vector<std::string> substituted;
  if (stand_in) {
    substituted.reserve(sentences.size());
    for (const auto& t : sentences) {
      if (t.find(kCommaStandIn) != std::string::npos)
        throw bad_input("a sentence holds U+E000, which stands in for ',' while whole pieces with commas are trained")
            .file(path);
      substituted.push_back(with_stand_in(t));
    }
  }
  for (const auto& t : stand_in ? substituted : sentences) sents.push_back(t.c_str());
  char* model = nullptr;
  size_t model_len = 0;
  char err[1024] = {0};
  if (spm_api().train(argv.data(), long(argv.size()), sents.data(), long(sents.size()), &model,
                      &model_len, err, sizeof err) != 0)
    throw bad_input(std::string("SentencePiece training failed: ") + err)
        .file(path)
        .hint("a BPE model with byte fallback needs vocab_size above 259 + the distinct "
              "characters of the corpus");
  std::string proto(model, model_len);
  spm_api().free_buffer(model);
  if (stand_in) proto = replace_in_model_proto(proto, kCommaStandIn, ",");
  write_file_atomically(path, proto);
}

}  // namespace mg
