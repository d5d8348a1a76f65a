// .npy header: magic "\x93NUMPY", version (1.0: uint16 length; 2.0/3.0: uint32), then a
// Python dict literal with exactly the keys descr, fortran_order, shape.
#include "dataprep/npy/npy_header.h"

#include <cctype>
#include <map>

#include "core/error.h"

namespace mg::npy_detail {
namespace {

constexpr int64_t kMaxHeaderLen = 1 << 20;  // numpy itself refuses headers over ~10 kB

// A cursor over the dictionary text; every failure names the file and the field.
class DictParser {
 public:
  DictParser(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  std::map<std::string, std::string> parse() {
    std::map<std::string, std::string> out;
    expect('{', "header");
    while (skip_ws(), peek() != '}') {
      std::string key = string_literal("header");
      expect(':', key);
      skip_ws();
      std::string value = peek() == '(' ? tuple_text(key) : scalar_text(key);
      if (!out.emplace(key, value).second) fail("header", "duplicate key '" + key + "'");
      skip_ws();
      if (peek() == ',') ++i_;
      else if (peek() != '}') fail(key, "expected ',' or '}' after the value");
    }
    ++i_;
    return out;
  }

  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    throw bad_input("garbled .npy header: " + msg).file(path_).field(field);
  }

 private:
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void skip_ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void expect(char c, const std::string& field) {
    skip_ws();
    if (peek() != c) fail(field, std::string("expected '") + c + "'");
    ++i_;
  }
  std::string string_literal(const std::string& field) {
    skip_ws();
    char q = peek();
    if (q != '\'' && q != '"') fail(field, "expected a quoted key or value");
    size_t end = s_.find(q, i_ + 1);
    if (end == std::string::npos) fail(field, "unterminated string");
    std::string v = s_.substr(i_ + 1, end - i_ - 1);
    i_ = end + 1;
    return v;
  }
  std::string tuple_text(const std::string& field) {
    size_t end = s_.find(')', i_);
    if (end == std::string::npos) fail(field, "unterminated tuple");
    std::string v = s_.substr(i_, end - i_ + 1);
    i_ = end + 1;
    return v;
  }
  std::string scalar_text(const std::string& field) {
    if (peek() == '\'' || peek() == '"') return "'" + string_literal(field);
    size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      ++i_;
    if (i_ == start) fail(field, "expected a value");
    return s_.substr(start, i_ - start);
  }

  std::string s_;     // the dictionary text (a copy: callers pass temporaries)
  std::string path_;
  size_t i_ = 0;
};

std::vector<int64_t> parse_shape(const std::string& t, const DictParser& p) {
  std::vector<int64_t> shape;
  size_t i = 1;  // after '('
  while (true) {
    while (i < t.size() && (t[i] == ' ' || t[i] == ',')) ++i;
    if (i >= t.size() || t[i] == ')') break;
    if (!std::isdigit(static_cast<unsigned char>(t[i])))
      p.fail("shape", "expected non-negative integers in " + t);
    int64_t v = 0;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) {
      if (v > (int64_t(1) << 48)) p.fail("shape", "dimension too large in " + t);
      v = v * 10 + (t[i++] - '0');
    }
    if (i < t.size() && t[i] == 'L') ++i;  // Python 2 long suffix
    shape.push_back(v);
  }
  return shape;
}

// Text dtypes ('<U<n>' UTF-32, '|S<n>' bytes) are parsed so that an archive's string
// members (AMASS `gender`) can be read; numeric readers refuse them.
int64_t text_item_size(const std::string& dtype) {
  if (dtype.size() < 3 || (dtype.compare(0, 2, "<U") != 0 && dtype.compare(0, 2, "|S") != 0)) return 0;
  int64_t n = 0;
  for (size_t i = 2; i < dtype.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(dtype[i])) || n > 4096) return 0;
    n = n * 10 + (dtype[i] - '0');
  }
  return n == 0 ? 0 : (dtype[0] == '<' ? 4 * n : n);
}

int64_t item_size_of(const std::string& dtype, const std::string& path) {
  if (dtype == "<f4" || dtype == "<i4" || dtype == "<u4") return 4;
  if (dtype == "<f8" || dtype == "<i8" || dtype == "<u8") return 8;
  if (dtype == "<i2") return 2;
  if (int64_t n = text_item_size(dtype)) return n;
  if (!dtype.empty() && dtype[0] == '>')
    throw bad_input("big-endian dtype '" + dtype + "' is not supported")
        .file(path).field("descr").hint("convert with numpy: a.astype(a.dtype.newbyteorder('<'))");
  throw bad_input("unsupported dtype '" + dtype + "'")
      .file(path).field("descr").hint(dtype == "|O" ? "a pickled object array: save it as numbers or text"
                                                    : "expected <f4, <f8, <i8, <i4, <i2, <u8 or <u4");
}

uint32_t little_u32(const std::string& b, size_t at, int bytes) {
  uint32_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + k]);
  return v;
}

}  // namespace

NpyHeader parse_header(const std::string& b, int64_t file_size, const std::string& path) {
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0)
    throw bad_input(b.size() < 10 ? "file too short for an .npy header" : "bad magic string")
        .file(path).field("magic").hint("not a NumPy .npy file");
  NpyHeader h;
  h.major = static_cast<unsigned char>(b[6]);
  h.minor = static_cast<unsigned char>(b[7]);
  if (h.major < 1 || h.major > 3 || h.minor != 0)
    throw bad_input("unsupported format version " + std::to_string(h.major) + "." +
                    std::to_string(h.minor)).file(path).field("version");
  const int len_bytes = h.major == 1 ? 2 : 4;
  const int64_t prefix = 8 + len_bytes;
  if (int64_t(b.size()) < prefix) throw bad_input("truncated header").file(path).field("header_len");
  const int64_t hlen = little_u32(b, 8, len_bytes);
  if (hlen > kMaxHeaderLen || prefix + hlen > file_size)
    throw bad_input("header length " + std::to_string(hlen) + " is absurd for a file of " +
                    std::to_string(file_size) + " bytes").file(path).field("header_len");
  h.data_offset = prefix + hlen;
  DictParser p(b.substr(size_t(prefix), size_t(hlen)), path);
  auto dict = p.parse();
  for (const char* key : {"descr", "fortran_order", "shape"})
    if (!dict.count(key)) p.fail(key, std::string("missing key '") + key + "'");
  if (dict.size() != 3) p.fail("header", "unexpected extra keys");
  const std::string& descr = dict["descr"];
  if (descr.empty() || descr[0] != '\'') p.fail("descr", "expected a dtype string");
  h.dtype = descr.substr(1);
  h.item_size = item_size_of(h.dtype, path);
  const std::string& fo = dict["fortran_order"];
  if (fo == "True")
    throw bad_input("Fortran-order arrays are not supported").file(path).field("fortran_order")
        .hint("save a C-contiguous array (np.ascontiguousarray)");
  if (fo != "False") p.fail("fortran_order", "expected True or False, got " + fo);
  if (dict["shape"].empty() || dict["shape"][0] != '(') p.fail("shape", "expected a tuple");
  h.shape = parse_shape(dict["shape"], p);
  int64_t count = 1;
  for (int64_t d : h.shape) {
    if (d != 0 && count > (int64_t(1) << 50) / d) p.fail("shape", "too many elements");
    count *= d;
  }
  if (file_size - h.data_offset < count * h.item_size)
    throw bad_input("data has " + std::to_string(file_size - h.data_offset) + " bytes, shape needs " +
                    std::to_string(count * h.item_size)).file(path).field("data")
        .hint("the file is truncated");
  return h;
}

std::string format_header(const std::string& dtype, const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + (i + 1 < shape.size() ? ", " : "");
  if (shape.size() == 1) s += ",";
  s += ")";
  std::string dict = "{'descr': '" + dtype + "', 'fortran_order': False, 'shape': " + s + ", }";
  size_t total = 10 + dict.size() + 1;             // prefix + dict + '\n'
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += char(1);
  out += char(0);
  out += char(dict.size() & 0xff);
  out += char((dict.size() >> 8) & 0xff);
  return out + dict;
}

}  // namespace mg::npy_detail
