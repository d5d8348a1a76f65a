#include "dataprep/tokenizer/tokenizer.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "dataprep/tokenizer/spm_library.h"

namespace mg {

void Tokenizer::Free::operator()(mg_spm* p) const { spm_api().free(p); }

Tokenizer::Tokenizer(const std::string& model_path) : path_(model_path) {
  if (!std::filesystem::is_regular_file(model_path))
    throw bad_input("tokenizer model not found").file(model_path)
        .hint("set the tokenizer path to the base model's tokenizer.model");
  const std::string bytes = read_file(model_path);
  char err[512] = {0};
  mg_spm* sp = spm_api().load(bytes.data(), bytes.size(), err, sizeof err);
  if (!sp)
    throw bad_input(std::string("not a SentencePiece model (") + err + ")")
        .file(model_path)
        .hint("expected a tokenizer.model (SentencePiece ModelProto), e.g. LLaMA's");
  sp_.reset(sp);
  sha256_ = sha256_hex(bytes);
}

Tokenizer::~Tokenizer() = default;
Tokenizer::Tokenizer(Tokenizer&&) noexcept = default;
Tokenizer& Tokenizer::operator=(Tokenizer&&) noexcept = default;

std::vector<int> Tokenizer::encode(const std::string& text) const {
  std::vector<int> ids(text.size() + 8);
  long n = spm_api().encode(sp_.get(), text.data(), text.size(), ids.data(), long(ids.size()));
  if (n > long(ids.size())) {  // byte fallback can exceed one id per byte
    ids.resize(size_t(n));
    n = spm_api().encode(sp_.get(), text.data(), text.size(), ids.data(), long(ids.size()));
  }
  if (n < 0) throw internal_error("SentencePiece encode failed").file(path_);
  ids.resize(size_t(n));
  return ids;
}

std::string Tokenizer::decode(const std::vector<int>& ids) const {
  const int n = vocab_size();
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] < 0 || ids[i] >= n)
      throw bad_input("token id " + std::to_string(ids[i]) + " is outside the vocabulary (" +
                      std::to_string(n) + ")")
          .file(path_)
          .row(int64_t(i));
  std::string text(ids.size() * 8 + 16, '\0');
  long len = spm_api().decode(sp_.get(), ids.data(), long(ids.size()), &text[0], long(text.size()));
  if (len > long(text.size())) {
    text.resize(size_t(len));
    len = spm_api().decode(sp_.get(), ids.data(), long(ids.size()), &text[0], long(text.size()));
  }
  if (len < 0) throw internal_error("SentencePiece decode failed").file(path_);
  text.resize(size_t(len));
  return text;
}

std::string Tokenizer::piece(int id) const {
  if (id < 0 || id >= vocab_size())
    throw internal_error("piece id " + std::to_string(id) + " is outside the vocabulary")
        .file(path_);
  std::string p(64, '\0');
  long len = spm_api().piece(sp_.get(), id, &p[0], long(p.size()));
  if (len > long(p.size())) {
    p.resize(size_t(len));
    len = spm_api().piece(sp_.get(), id, &p[0], long(p.size()));
  }
  p.resize(size_t(len));
  return p;
}

int Tokenizer::bos_id() const { return spm_api().special_id(sp_.get(), 0); }
int Tokenizer::eos_id() const { return spm_api().special_id(sp_.get(), 1); }
int Tokenizer::pad_id() const { return spm_api().special_id(sp_.get(), 2); }
int Tokenizer::unk_id() const { return spm_api().special_id(sp_.get(), 3); }
int Tokenizer::vocab_size() const { return spm_api().vocab_size(sp_.get()); }

}  // namespace mg
