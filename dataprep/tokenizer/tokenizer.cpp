#include "dataprep/tokenizer/tokenizer.h"

#include <sentencepiece_processor.h>

#include <filesystem>

#include "dataprep/core/atomic_file.h"
#include "dataprep/core/error.h"
#include "dataprep/core/sha256.h"

namespace mg {
namespace {

// SentencePiece reports a protobuf that does not parse with a source-line dump; say it
// in words. Other failures (no <unk>, bad normalizer, ...) keep SentencePiece's text.
std::string load_failure_reason(const sentencepiece::util::Status& status) {
  if (status.ok()) return "it has no pieces";
  const std::string m = status.message();
  if (m.find("ParseFromArray") != std::string::npos) return "not a ModelProto protobuf";
  return m;
}

}  // namespace

Tokenizer::Tokenizer(const std::string& model_path) : path_(model_path) {
  if (!std::filesystem::is_regular_file(model_path))
    throw bad_input("tokenizer model not found").file(model_path)
        .hint("set the tokenizer path to the base model's tokenizer.model");
  const std::string bytes = read_file(model_path);
  auto sp = std::make_unique<sentencepiece::SentencePieceProcessor>();
  const auto status = sp->LoadFromSerializedProto(bytes);
  if (!status.ok() || sp->GetPieceSize() <= 0)
    throw bad_input("not a SentencePiece model (" + load_failure_reason(status) + ")")
        .file(model_path)
        .hint("expected a tokenizer.model (SentencePiece ModelProto), e.g. LLaMA's");
  sp_ = std::move(sp);
  sha256_ = sha256_hex(bytes);
}

Tokenizer::~Tokenizer() = default;
Tokenizer::Tokenizer(Tokenizer&&) noexcept = default;
Tokenizer& Tokenizer::operator=(Tokenizer&&) noexcept = default;

std::vector<int> Tokenizer::encode(const std::string& text) const {
  std::vector<int> ids;
  const auto status = sp_->Encode(text, &ids);
  if (!status.ok())
    throw internal_error("SentencePiece encode failed: " + status.ToString()).file(path_);
  return ids;
}

std::string Tokenizer::decode(const std::vector<int>& ids) const {
  const int n = sp_->GetPieceSize();
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] < 0 || ids[i] >= n)
      throw bad_input("token id " + std::to_string(ids[i]) + " is outside the vocabulary (" +
                      std::to_string(n) + ")")
          .file(path_)
          .row(int64_t(i));
  std::string text;
  const auto status = sp_->Decode(ids, &text);
  if (!status.ok())
    throw internal_error("SentencePiece decode failed: " + status.ToString()).file(path_);
  return text;
}

std::string Tokenizer::piece(int id) const {
  if (id < 0 || id >= sp_->GetPieceSize())
    throw internal_error("piece id " + std::to_string(id) + " is outside the vocabulary")
        .file(path_);
  return sp_->IdToPiece(id);
}

int Tokenizer::bos_id() const { return sp_->bos_id(); }
int Tokenizer::eos_id() const { return sp_->eos_id(); }
int Tokenizer::pad_id() const { return sp_->pad_id(); }
int Tokenizer::unk_id() const { return sp_->unk_id(); }
int Tokenizer::vocab_size() const { return sp_->GetPieceSize(); }

}  // namespace mg
