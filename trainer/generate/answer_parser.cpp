#include "trainer/generate/answer_parser.h"

#include <cctype>

#include "core/error.h"
#include "core/strings.h"

namespace mg {
namespace {

// "" on success, else the reason.
std::string strict_parse(const std::string& text, int64_t codebook, std::vector<int64_t>& out) {
  out.clear();
  if (text.empty()) return "empty answer";
  size_t i = 0;
  while (i < text.size()) {
    if (!std::isdigit(static_cast<unsigned char>(text[i])))
      return "unexpected character '" + std::string(1, text[i]) + "' at " + std::to_string(i);
    int64_t v = 0;
    const size_t start = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      if (i - start > 6) return "number too long at " + std::to_string(start);
      v = v * 10 + (text[i++] - '0');
    }
    if (i - start > 1 && text[start] == '0') return "leading zero at " + std::to_string(start);
    if (v >= codebook) return "code " + std::to_string(v) + " >= codebook size " + std::to_string(codebook);
    out.push_back(v);
    if (i == text.size()) break;
    if (text[i] != ',') return "unexpected character '" + std::string(1, text[i]) + "' at " + std::to_string(i);
    if (++i == text.size()) return "trailing comma";
  }
  return "";
}

}  // namespace

ParsedAnswer parse_code_answer(const std::string& answer, int64_t codebook_size) {
  ParsedAnswer r;
  const std::string text = trim(answer);
  r.error = strict_parse(text, codebook_size, r.codes);
  r.strict_ok = r.error.empty();
  if (r.strict_ok) return r;
  r.codes.clear();
  for (size_t i = 0; i < text.size();) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) { ++i; continue; }
    int64_t v = 0;
    size_t n = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      if (n++ < 9) v = v * 10 + (text[i] - '0');
      ++i;
    }
    if (v >= codebook_size) break;
    r.codes.push_back(v);
  }
  return r;
}

std::vector<int64_t> parse_code_list(const std::string& text, int64_t codebook_size,
                                     const std::string& what) {
  std::vector<int64_t> codes;
  std::string err = strict_parse(trim(text), codebook_size, codes);
  if (!err.empty()) throw bad_input("bad code list '" + text + "': " + err).field(what);
  return codes;
}

}  // namespace mg
