#include "trainer/generate/answer_parser.h"

#include <algorithm>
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

std::vector<int64_t> lenient_parse(const std::string& text, int64_t codebook_size) {
  std::vector<int64_t> codes;
  for (size_t i = 0; i < text.size();) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) { ++i; continue; }
    int64_t v = 0;
    size_t n = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      if (n++ < 9) v = v * 10 + (text[i] - '0');
      ++i;
    }
    if (v >= codebook_size) break;
    codes.push_back(v);
  }
  return codes;
}

std::vector<std::string> split_fields(const std::string& text) {
  std::vector<std::string> fields(1);
  for (char c : text) {
    if (c == ';') fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

// The motion of a key-list answer. keys_first: s0,k1,s1,...: key j is placed after run
// j-1 when that run exists; further runs follow. keys_then_motion: the runs as written
// (each opens with its key).
std::vector<int64_t> join_runs(const std::vector<int64_t>& keys, const std::vector<std::vector<int64_t>>& runs,
                               AnswerLayout layout) {
  std::vector<int64_t> codes;
  for (size_t j = 0; j < runs.size(); ++j) {
    if (layout == AnswerLayout::KeysFirst && j > 0 && j <= keys.size()) codes.push_back(keys[j - 1]);
    codes.insert(codes.end(), runs[j].begin(), runs[j].end());
  }
  return codes;
}

std::string strict_key_list(const std::string& text, int64_t codebook, AnswerLayout layout,
                            std::vector<int64_t>& out) {
  out.clear();
  const std::vector<std::string> fields = split_fields(text);
  std::vector<int64_t> keys;
  if (std::string e = strict_parse(fields[0], codebook, keys); !e.empty()) return "keys: " + e;
  if (fields.size() != keys.size() + 2)
    return std::to_string(keys.size()) + " keys need " + std::to_string(keys.size() + 1) + " runs after them, found " +
           std::to_string(fields.size() - 1);
  std::vector<std::vector<int64_t>> runs(fields.size() - 1);
  for (size_t j = 1; j < fields.size(); ++j) {
    if (!fields[j].empty())
      if (std::string e = strict_parse(fields[j], codebook, runs[j - 1]); !e.empty())
        return "run " + std::to_string(j - 1) + ": " + e;
    if (layout == AnswerLayout::KeysThenMotion && j > 1 && (runs[j - 1].empty() || runs[j - 1][0] != keys[j - 2]))
      return "run " + std::to_string(j - 1) + " does not open with key " + std::to_string(keys[j - 2]);
  }
  out = join_runs(keys, runs, layout);
  return "";
}


}  // namespace

ParsedAnswer parse_code_answer(const std::string& answer, int64_t codebook_size, AnswerLayout layout,
                               int64_t max_codes) {
  ParsedAnswer r;
  const std::string text = trim(answer);
  r.error = has_key_list(layout) ? strict_key_list(text, codebook_size, layout, r.codes)
                                    : strict_parse(text, codebook_size, r.codes);
  r.strict_ok = r.error.empty();
  if (!r.strict_ok) {
    const std::vector<std::string> fields = split_fields(text);
    if (!has_key_list(layout) || fields.size() < 2) {
      r.codes = lenient_parse(text, codebook_size);
    } else {
      std::vector<std::vector<int64_t>> runs;
      for (size_t j = 1; j < fields.size(); ++j) runs.push_back(lenient_parse(fields[j], codebook_size));
      r.codes = join_runs(lenient_parse(fields[0], codebook_size), runs, layout);
    }
  }
  if (int64_t(r.codes.size()) > max_codes) r.codes.resize(size_t(max_codes));
  if (layout == AnswerLayout::Reversed) std::reverse(r.codes.begin(), r.codes.end());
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
