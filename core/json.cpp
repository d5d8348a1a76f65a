#include "core/json.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"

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
    fail(std::string("unexpected character '") + c + "'");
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

  static void append_utf8(std::string& out, uint32_t cp) {
    if (cp < 0x80) out += char(cp);
    else if (cp < 0x800) { out += char(0xC0 | (cp >> 6)); out += char(0x80 | (cp & 0x3F)); }
    else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12)); out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18)); out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F)); out += char(0x80 | (cp & 0x3F));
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
        default: fail(std::string("bad escape '\\") + e + "'");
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
    std::string text = s_.substr(start, pos_ - start);
    if (integral) {
      errno = 0;
      long long v = std::strtoll(text.c_str(), nullptr, 10);
      if (errno == ERANGE) fail("integer out of 64-bit range: " + text);
      return Json(int64_t(v));
    }
    double d = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(d)) fail("number out of range: " + text);
    return Json(d);
  }

  const std::string& s_;
  const std::string& src_;
  int max_depth_;
  size_t pos_ = 0;
};

void dump_string(std::string& out, const std::string& s) {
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

}  // namespace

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

void Json::dump_to(std::string& out, int indent, int level) const {
  auto newline = [&](int lvl) {
    if (indent > 0) { out += '\n'; out.append(size_t(indent * lvl), ' '); }
  };
  switch (type_) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += bool_ ? "true" : "false"; break;
    case Type::Number: {
      if (is_int_) { out += std::to_string(int_); break; }
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", num_);
      out += buf;
      break;
    }
    case Type::String: dump_string(out, str_); break;
    case Type::Array: {
      out += '[';
      for (size_t i = 0; i < arr_->size(); ++i) {
        if (i) out += indent > 0 ? "," : ",";
        newline(level + 1);
        (*arr_)[i].dump_to(out, indent, level + 1);
      }
      if (!arr_->empty()) newline(level);
      out += ']';
      break;
    }
    case Type::Object: {
      out += '{';
      bool first = true;
      for (const auto& [k, v] : *obj_) {
        if (!first) out += ',';
        first = false;
        newline(level + 1);
        dump_string(out, k);
        out += indent > 0 ? ": " : ":";
        v.dump_to(out, indent, level + 1);
      }
      if (!obj_->empty()) newline(level);
      out += '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

Json Json::parse(const std::string& text, const std::string& source, int max_depth) {
  return Parser(text, source, max_depth).parse_document();
}

}  // namespace mg
