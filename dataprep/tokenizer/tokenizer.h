#pragma once
// SentencePiece tokenizer wrapper (the base model's tokenizer.model). BOS/EOS/pad ids
// come from the model; LLaMA's has no pad id (pad_id() == -1).
#include <memory>
#include <cstdint>
#include <string>
#include <vector>

struct mg_spm;

namespace mg {

class Tokenizer {
 public:
  // Throws mg::Error (BadInput) naming the file if it is missing or not a
  // SentencePiece model.
  explicit Tokenizer(const std::string& model_path);
  ~Tokenizer();
  Tokenizer(Tokenizer&&) noexcept;
  Tokenizer& operator=(Tokenizer&&) noexcept;

  std::vector<int> encode(const std::string& text) const;  // no BOS/EOS added
  std::string decode(const std::vector<int>& ids) const;
  std::string piece(int id) const;
  int bos_id() const;
  int eos_id() const;
  int pad_id() const;   // -1 when the model has none
  int unk_id() const;
  int vocab_size() const;
  const std::string& path() const { return path_; }
  const std::string& sha256() const { return sha256_; }  // of the model file

 private:
  struct Free { void operator()(mg_spm* p) const; };
  std::unique_ptr<mg_spm, Free> sp_;  // loaded through the shim (spm_library.h)
  std::string path_, sha256_;
};

// Options for training a small BPE tokenizer (the demo has no LLaMA tokenizer to ship).
struct TokenizerTrainOptions {
  int vocab_size = 512;
  bool split_digits = true;    // LLaMA-style: one token per digit
  bool byte_fallback = true;
  std::vector<std::string> whole_pieces;  // always one piece each (user-defined symbols); may hold ','
};
// The whole pieces that make every code of a list one token: "c" (where a list starts)
// and ",c" (after a code) for c in [0, codebook_size) (docs/method.md#demo-tokenizer).
std::vector<std::string> code_pieces(int64_t codebook_size);
// Trains a SentencePiece BPE model on `sentences` and writes `<model_prefix>.model`
// atomically. Ids: 0 <unk>, 1 <s>, 2 </s> (LLaMA's convention).
void train_tokenizer(const std::vector<std::string>& sentences, const std::string& model_prefix,
                     const TokenizerTrainOptions& options);

}  // namespace mg
