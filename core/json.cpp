#include "core/json.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/error.h"
#include "core/utf8.h"

namespace mg {
namespace {

const char* type_name(Json::Type t) {
  switch (t) {
    case Json::Type::Null: return "null";
    case Json::Type::Bool: return "boolean";
    case Json::Type::Number: return "number";
    case Json::Type::String: return "string";
    case Json::Type::Array: return "array";
    case Json::Type::Object: return "object";
  }
  return "?";
}

Error mismatch(const std::string& what, const char* expected, Json::Type got) {
  return bad_input(what + ": expected " + expected + ", got " + type_name(got));
}

class Parser {
 public:
  Parser(const std::string& s, const std::string& src, int max_depth)
      : s_(s), src_(src), max_depth_(max_depth) {}

  Json parse_document() {
    skip_ws();
    Json v = value(0);
    skip_ws();
    if (pos_ != s_.size()) fail("trailing characters after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& msg) {
    throw bad_input("invalid JSON at byte " + std::to_string(pos_) + ": " + msg).file(src_);
  }
  void skip_ws() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  char peek() { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void expect_word(const char* w) {
    for (const char* p = w; *p; ++p, ++pos_)
      if (pos_ >= s_.size() || s_[pos_] != *p) fail(std::string("expected '") + w + "'");
  }

  Json value(int depth) {
    if (depth > max_depth_) fail("nesting deeper than " + std::to_string(max_depth_));
    if (pos_ >= s_.size()) fail("unexpected end of input");
    char c = s_[pos_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return Json(string());
    if (c == 't') { expect_word("true"); return Json(true); }
    if (c == 'f') { expect_word("false"); return Json(false); }
    if (c == 'n') { expect_word("null"); return Json(); }
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    fail("unexpected character " + quoted_byte(c));
  }

  static std::string quoted_byte(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) return std::string("'") + c + "'";
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02X", u);
    return buf;
  }

  Json object(int depth) {
    ++pos_;
    Json::Object obj;
    skip_ws();
    if (peek() == '}') { ++pos_; return Json(std::move(obj)); }
    for (;;) {
      skip_ws();
      if (peek() != '"') fail("expected a string key");
      std::string key = string();
      skip_ws();
      if (peek() != ':') fail("expected ':'");
      ++pos_;
      skip_ws();
      if (obj.count(key)) fail("duplicate key \"" + key + "\"");
      obj.emplace(key, value(depth + 1));
      skip_ws();
      if (peek() == ',') { ++pos_; continue; }
      if (peek() == '}') { ++pos_; return Json(std::move(obj)); }
      fail("expected ',' or '}'");
    }
  }

  Json array(int depth) {
    ++pos_;
    Json::Array arr;
    skip_ws();
    if (peek() == ']') { ++pos_; return Json(std::move(arr)); }
    for (;;) {
      skip_ws();
      arr.push_back(value(depth + 1));
      skip_ws();
      if (peek() == ',') { ++pos_; continue; }
      if (peek() == ']') { ++pos_; return Json(std::move(arr)); }
      fail("expected ',' or ']'");
    }
  }

  uint32_t hex4() {
    if (pos_ + 4 > s_.size()) fail("truncated \\u escape");
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      char c = s_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= uint32_t(c - '0');
      else if (c >= 'a' && c <= 'f') v |= uint32_t(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= uint32_t(c - 'A' + 10);
      else fail("bad hex digit in \\u escape");
    }
    return v;
  }

  std::string string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail("unterminated string");
      unsigned char c = static_cast<unsigned char>(s_[pos_++]);
      if (c == '"') return out;
      if (c < 0x20) fail("control character in string");
      if (c >= 0x80) {
        --pos_;
        const size_t len = utf8_sequence_length(reinterpret_cast<const unsigned char*>(s_.data()),
                                                pos_, s_.size());
        if (len == 0) fail("invalid UTF-8 in string");
        out.append(s_, pos_, len);
        pos_ += len;
        continue;
      }
      if (c != '\\') { out += char(c); continue; }
      if (pos_ >= s_.size()) fail("unterminated escape");
      char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          uint32_t cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (pos_ + 2 > s_.size() || s_[pos_] != '\\' || s_[pos_ + 1] != 'u')
              fail("unpaired surrogate");
            pos_ += 2;
            uint32_t lo = hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) fail("bad low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("unpaired surrogate");
          }
          append_utf8(out, cp);
          break;
        }
        default: fail("bad escape after '\\': " + quoted_byte(e));
      }
    }
  }

  Json number() {
    size_t start = pos_;
    bool integral = true;
    if (peek() == '-') ++pos_;
    if (peek() == '0') ++pos_;
    else if (peek() >= '1' && peek() <= '9') while (std::isdigit((unsigned char)peek())) ++pos_;
    else fail("bad number");
    if (peek() == '.') {
      integral = false; ++pos_;
      if (!std::isdigit((unsigned char)peek())) fail("bad number fraction");
      while (std::isdigit((unsigned char)peek())) ++pos_;
    }
    if (peek() == 'e' || peek() == 'E') {
      integral = false; ++pos_;
      if (peek() == '+' || peek() == '-') ++pos_;
      if (!std::isdigit((unsigned char)peek())) fail("bad number exponent");
      while (std::isdigit((unsigned char)peek())) ++pos_;
    }
    // from_chars: exact, and independent of the C locale's decimal separator.
    const char* first = s_.data() + start;
    const char* last = s_.data() + pos_;
    const std::string text(first, last);
    if (integral) {
      int64_t v = 0;
      if (std::from_chars(first, last, v).ec != std::errc()) fail("integer out of 64-bit range: " + text);
      return Json(v);
    }
    double d = 0;
    const std::errc ec = std::from_chars(first, last, d).ec;
    if (ec == std::errc::result_out_of_range && decimal_exponent(text) < 0)
      return Json(text[0] == '-' ? -0.0 : 0.0);  // underflow rounds to zero, as everywhere
    if (ec != std::errc() || !std::isfinite(d)) fail("number out of range: " + text);
    return Json(d);
  }

  // The power of ten of the leading digit of a valid JSON number ("0.002e-5": -8).
  static int64_t decimal_exponent(const std::string& t) {
    const size_t e = t.find_first_of("eE");
    const std::string mantissa = t.substr(0, e);
    const int64_t exp = e == std::string::npos ? 0 : std::strtoll(t.c_str() + e + 1, nullptr, 10);
    const size_t point = std::min(mantissa.find('.'), mantissa.size());
    const size_t lead = mantissa.find_first_of("123456789");
    if (lead == std::string::npos) return -1;  // all zeros: a zero never overflows
    return exp + (lead < point ? int64_t(point - lead) - 1 : -int64_t(lead - point));
  }

  const std::string& s_;
  const std::string& src_;
  int max_depth_;
  size_t pos_ = 0;
};

// "a.b[2].c" for messages; the top level is "(top level)".
std::string shown_path(const std::string& path) {
  return path.empty() ? "(top level)" : escape_invalid_utf8(path[0] == '.' ? path.substr(1) : path);
}

void dump_string(std::string& out, const std::string& s, const std::string& path) {
  const size_t bad = first_invalid_utf8(s);
  if (bad != std::string::npos)
    throw bad_input("text is not valid UTF-8 (byte " + std::to_string(bad) + " of \"" +
                    escape_invalid_utf8(s) + "\"); JSON holds UTF-8 only")
        .field(shown_path(path));
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += char(c);
        }
    }
  }
  out += '"';
}

void dump_number(std::string& out, double v, const std::string& path) {
  if (!std::isfinite(v))
    throw internal_error(std::string(std::isnan(v) ? "NaN" : "an infinite number") +
                         " cannot be written as JSON")
        .field(shown_path(path))
        .hint("a field that may have no value is written with Json::number_or_null");
  // The shortest digits that parse back to v, laid out as Python's repr does: fixed
  // notation for decimal exponents -4 .. 15 (0.0005, 1e+16), scientific otherwise.
  char buf[400];
  char* end = std::to_chars(buf, buf + sizeof buf - 1, v, std::chars_format::scientific).ptr;
  *end = '\0';
  const int exp = std::atoi(std::find(buf, end, 'e') + 1);
  if (exp >= -4 && exp < 16) end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed).ptr;
  const size_t start = out.size();
  out.append(buf, size_t(end - buf));
  // Keep the type on a round trip: 1.0 stays a double, not the integer 1.
  if (out.find_first_of(".e", start) == std::string::npos) out += ".0";
}

}  // namespace

Json::Json(uint64_t v) {
  if (v <= uint64_t(std::numeric_limits<int64_t>::max())) *this = Json(int64_t(v));
  else *this = Json(double(v));
}

Json Json::number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(); }

bool Json::as_bool(const std::string& what) const {
  if (!is_bool()) throw mismatch(what, "a boolean", type_);
  return bool_;
}
double Json::as_double(const std::string& what) const {
  if (!is_number()) throw mismatch(what, "a number", type_);
  return num_;
}
int64_t Json::as_int(const std::string& what) const {
  if (!is_integer()) throw mismatch(what, "an integer", type_);
  return int_;
}
const std::string& Json::as_string(const std::string& what) const {
  if (!is_string()) throw mismatch(what, "a string", type_);
  return str_;
}
const Json::Array& Json::as_array(const std::string& what) const {
  if (!is_array()) throw mismatch(what, "an array", type_);
  return *arr_;
}
const Json::Object& Json::as_object(const std::string& what) const {
  if (!is_object()) throw mismatch(what, "an object", type_);
  return *obj_;
}

bool Json::contains(const std::string& key) const {
  return is_object() && obj_->count(key) > 0;
}
const Json& Json::at(const std::string& key) const {
  const Object& o = as_object("object");
  auto it = o.find(key);
  if (it == o.end()) throw bad_input("missing key \"" + key + "\"");
  return it->second;
}
Json& Json::operator[](const std::string& key) {
  if (is_null()) *this = object();
  if (!is_object()) throw internal_error("Json::operator[] on a non-object");
  if (obj_.use_count() > 1) obj_ = std::make_shared<Object>(*obj_);  // copy on write
  return (*obj_)[key];
}
void Json::push_back(Json v) {
  if (is_null()) *this = array();
  if (!is_array()) throw internal_error("Json::push_back on a non-array");
  if (arr_.use_count() > 1) arr_ = std::make_shared<Array>(*arr_);
  arr_->push_back(std::move(v));
}
size_t Json::size() const {
  if (is_array()) return arr_->size();
  if (is_object()) return obj_->size();
  return 0;
}

void Json::dump_to(std::string& out, int indent, int level, std::string& path) const {
  auto newline = [&](int lvl) {
    if (indent > 0) { out += '\n'; out.append(size_t(indent * lvl), ' '); }
  };
  switch (type_) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += bool_ ? "true" : "false"; break;
    case Type::Number:
      if (is_int_) out += std::to_string(int_);
      else dump_number(out, num_, path);
      break;
    case Type::String: dump_string(out, str_, path); break;
    case Type::Array: {
      out += '[';
      const size_t path_len = path.size();
      for (size_t i = 0; i < arr_->size(); ++i) {
        if (i) out += ',';
        newline(level + 1);
        path += "[" + std::to_string(i) + "]";
        (*arr_)[i].dump_to(out, indent, level + 1, path);
        path.resize(path_len);
      }
      if (!arr_->empty()) newline(level);
      out += ']';
      break;
    }
    case Type::Object: {
      out += '{';
      bool first = true;
      const size_t path_len = path.size();
      for (const auto& [k, v] : *obj_) {
        if (!first) out += ',';
        first = false;
        newline(level + 1);
        path += "." + k;
        dump_string(out, k, path);
        out += indent > 0 ? ": " : ":";
        v.dump_to(out, indent, level + 1, path);
        path.resize(path_len);
      }
      if (!obj_->empty()) newline(level);
      out += '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out, path;
  dump_to(out, indent, 0, path);
  return out;
}

Json Json::parse(const std::string& text, const std::string& source, int max_depth) {
  return Parser(text, source, max_depth).parse_document();
}

}  // namespace mg
