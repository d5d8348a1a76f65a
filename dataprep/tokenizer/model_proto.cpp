#include "dataprep/tokenizer/model_proto.h"

#include <cstdint>

#include "core/error.h"

namespace mg {
namespace {

constexpr int kLengthDelimited = 2;

struct Reader {
  const std::string& s;
  size_t at = 0;

  uint64_t varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (at >= s.size()) throw internal_error("SentencePiece model: truncated varint");
      const auto b = uint8_t(s[at++]);
      v |= uint64_t(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    throw internal_error("SentencePiece model: varint too long");
  }
  // The bytes of one field's value after its tag, by wire type.
  std::string value(int wire_type) {
    const size_t start = at;
    switch (wire_type) {
      case 0: varint(); break;
      case 1: skip(8); break;
      case 5: skip(4); break;
      case kLengthDelimited: {
        const uint64_t n = varint();
        skip(n);
        return s.substr(at - n, n);
      }
      default: throw internal_error("SentencePiece model: unsupported wire type " + std::to_string(wire_type));
    }
    return s.substr(start, at - start);
  }
  void skip(uint64_t n) {
    if (n > s.size() - at) throw internal_error("SentencePiece model: truncated field");
    at += n;
  }
};

void put_varint(std::string& out, uint64_t v) {
  for (; v >= 0x80; v >>= 7) out += char(uint8_t(v) | 0x80);
  out += char(v);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (size_t p = 0; (p = text.find(from, p)) != std::string::npos; p += to.size()) text.replace(p, from.size(), to);
  return text;
}

// Copies `message` field by field; each length-delimited value goes through
// edit(field number, value).
template <class Edit>
std::string map_fields(const std::string& message, Edit edit) {
  std::string out;
  Reader r{message};
  while (r.at < message.size()) {
    const uint64_t tag = r.varint();
    const int field = int(tag >> 3), wire = int(tag & 7);
    std::string v = r.value(wire);
    put_varint(out, tag);
    if (wire == kLengthDelimited) {
      v = edit(field, std::move(v));
      put_varint(out, v.size());
    }
    out += v;
  }
  return out;
}

}  // namespace

std::string replace_in_model_proto(const std::string& proto, const std::string& from, const std::string& to) {
  if (from.empty()) throw internal_error("replace_in_model_proto: nothing to replace");
  constexpr int kPieces = 1, kTrainerSpec = 2, kPieceText = 1;
  return map_fields(proto, [&](int field, std::string v) {
    if (field == kPieces)
      return map_fields(v, [&](int f, std::string t) { return f == kPieceText ? replaced(std::move(t), from, to) : t; });
    // Every length-delimited TrainerSpec field is a string (inputs, symbols, ...).
    if (field == kTrainerSpec)
      return map_fields(v, [&](int, std::string t) { return replaced(std::move(t), from, to); });
    return v;
  });
}

}  // namespace mg
