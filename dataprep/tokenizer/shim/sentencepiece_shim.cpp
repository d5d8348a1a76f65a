// See sentencepiece_shim.h: the only translation unit that includes SentencePiece.
#include "dataprep/tokenizer/shim/sentencepiece_shim.h"

#include <sentencepiece_processor.h>
#include <sentencepiece_trainer.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#define MG_EXPORT __attribute__((visibility("default")))

struct mg_spm {
  sentencepiece::SentencePieceProcessor sp;
};

namespace {

void set_error(char* err, size_t errlen, const std::string& msg) {
  if (!err || errlen == 0) return;
  std::strncpy(err, msg.c_str(), errlen - 1);
  err[errlen - 1] = '\0';
}

long copy_out(const std::string& s, char* out, long cap) {
  if (out && cap > 0) std::memcpy(out, s.data(), size_t(std::min<long>(cap, long(s.size()))));
  return long(s.size());
}

class VectorSentences : public sentencepiece::SentenceIterator {
 public:
  VectorSentences(const char* const* s, long n) : s_(s), n_(n) { load(); }
  bool done() const override { return i_ >= n_; }
  void Next() override { ++i_; load(); }
  const std::string& value() const override { return cur_; }
  sentencepiece::util::Status status() const override { return {}; }

 private:
  void load() { if (i_ < n_) cur_ = s_[i_]; }
  const char* const* s_;
  long n_, i_ = 0;
  std::string cur_;
};

}  // namespace

extern "C" {

MG_EXPORT mg_spm* mg_spm_load(const char* bytes, size_t len, char* err, size_t errlen) {
  auto* p = new mg_spm;
  const auto status = p->sp.LoadFromSerializedProto(std::string(bytes, len));
  if (!status.ok() || p->sp.GetPieceSize() <= 0) {
    const std::string m = status.ok() ? "it has no pieces" : std::string(status.message());
    set_error(err, errlen, m.find("ParseFromArray") != std::string::npos ? "not a ModelProto protobuf" : m);
    delete p;
    return nullptr;
  }
  return p;
}

MG_EXPORT void mg_spm_free(mg_spm* sp) { delete sp; }
MG_EXPORT int mg_spm_vocab_size(const mg_spm* sp) { return sp->sp.GetPieceSize(); }

MG_EXPORT int mg_spm_special_id(const mg_spm* sp, int which) {
  switch (which) {
    case 0: return sp->sp.bos_id();
    case 1: return sp->sp.eos_id();
    case 2: return sp->sp.pad_id();
    default: return sp->sp.unk_id();
  }
}

MG_EXPORT long mg_spm_encode(const mg_spm* sp, const char* text, size_t len, int* out, long cap) {
  std::vector<int> ids;
  if (!sp->sp.Encode(std::string(text, len), &ids).ok()) return -1;
  for (long i = 0; i < long(ids.size()) && i < cap; ++i) out[i] = ids[size_t(i)];
  return long(ids.size());
}

MG_EXPORT long mg_spm_decode(const mg_spm* sp, const int* ids, long n, char* out, long cap) {
  std::string text;
  if (!sp->sp.Decode(std::vector<int>(ids, ids + n), &text).ok()) return -1;
  return copy_out(text, out, cap);
}

MG_EXPORT long mg_spm_piece(const mg_spm* sp, int id, char* out, long cap) {
  return copy_out(sp->sp.IdToPiece(id), out, cap);
}

MG_EXPORT int mg_spm_train(const char* const* args, long n_args, const char* const* sentences,
                           long n, char** model, size_t* model_len, char* err, size_t errlen) {
  std::unordered_map<std::string, std::string> kwargs;
  for (long i = 0; i < n_args; ++i) {
    const std::string a = args[i];
    const auto eq = a.find('=');
    kwargs[a.substr(0, eq)] = eq == std::string::npos ? "" : a.substr(eq + 1);
  }
  VectorSentences it(sentences, n);
  std::string proto;
  const auto status = sentencepiece::SentencePieceTrainer::Train(kwargs, &it, &proto);
  if (!status.ok()) {
    set_error(err, errlen, status.ToString());
    return 1;
  }
  *model = static_cast<char*>(std::malloc(proto.size()));
  std::memcpy(*model, proto.data(), proto.size());
  *model_len = proto.size();
  return 0;
}

MG_EXPORT void mg_spm_free_buffer(char* p) { std::free(p); }
}
