// Validation of a safetensors header (format: safetensors.h, docs/formats.md#safetensors).
// Every number from the file is checked before it is used as a size or an offset,
// so that whatever the bytes are, the result is either a tensor table whose spans lie
// inside the file or an mg::Error naming the file and the tensor.
#include <algorithm>
#include <string>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"
#include "core/json.h"
#include "core/utf8.h"

namespace mg {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "tensor views expose the file's little-endian bytes as they are");

uint64_t read_le64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void check_utf8(const uint8_t* s, size_t n, const std::string& source) {
  const size_t bad = first_invalid_utf8(reinterpret_cast<const char*>(s), n);
  if (bad != std::string::npos)
    throw bad_input("header is not valid UTF-8 at byte " + std::to_string(8 + bad)).file(source);
}

Error tensor_error(const std::string& msg, const std::string& source, const std::string& name) {
  return bad_input(msg).file(source).field("tensor \"" + name + "\"");
}

// Number of bytes the shape needs, with overflow checks on every product.
uint64_t shape_bytes(const Json& shape_json, DType dtype, std::vector<int64_t>& shape,
                     const std::string& source, const std::string& name) {
  if (!shape_json.is_array()) throw tensor_error("\"shape\" must be an array", source, name);
  uint64_t bytes = dtype_size(dtype);
  for (const Json& d : shape_json.as_array()) {
    if (!d.is_integer() || d.as_int() < 0)
      throw tensor_error("\"shape\" entries must be non-negative integers", source, name);
    // Every prefix product must fit int64 (numel() multiplies in that order, and a
    // later zero dimension must not hide an earlier overflow); bytes >= numel.
    if (__builtin_mul_overflow(bytes, uint64_t(d.as_int()), &bytes) || bytes > uint64_t(INT64_MAX))
      throw tensor_error("shape is too large (byte count overflows 63 bits)", source, name);
    shape.push_back(d.as_int());
  }
  return bytes;
}

std::pair<uint64_t, uint64_t> parse_offsets(const Json& v, uint64_t buffer_size,
                                            const std::string& source, const std::string& name) {
  if (!v.is_array() || v.size() != 2)
    throw tensor_error("\"data_offsets\" must be an array [begin, end]", source, name);
  const Json& b = v.as_array()[0];
  const Json& e = v.as_array()[1];
  if (!b.is_integer() || !e.is_integer() || b.as_int() < 0 || e.as_int() < 0)
    throw tensor_error("\"data_offsets\" must be non-negative integers", source, name);
  uint64_t begin = uint64_t(b.as_int()), end = uint64_t(e.as_int());
  if (begin > end)
    throw tensor_error("data_offsets begin " + std::to_string(begin) + " > end " +
                           std::to_string(end), source, name);
  if (end > buffer_size)
    throw tensor_error("data_offsets end " + std::to_string(end) +
                           " is past the data buffer (" + std::to_string(buffer_size) +
                           " bytes)", source, name)
        .hint("the file is truncated or the header is wrong");
  return {begin, end};
}

void parse_entry(const std::string& name, const Json& v, uint64_t buffer_size,
                 const std::string& source, ParsedHeader& out) {
  if (!v.is_object()) throw tensor_error("entry must be an object", source, name);
  for (const auto& kv : v.as_object())
    if (kv.first != "dtype" && kv.first != "shape" && kv.first != "data_offsets")
      throw tensor_error("unexpected key \"" + kv.first + "\"", source, name)
          .hint("an entry has exactly dtype, shape and data_offsets");
  for (const char* key : {"dtype", "shape", "data_offsets"})
    if (!v.contains(key)) throw tensor_error(std::string("missing \"") + key + "\"", source, name);
  const Json& dtype_json = v.at("dtype");
  if (!dtype_json.is_string()) throw tensor_error("\"dtype\" must be a string", source, name);
  TensorView t;
  t.name = name;
  try {
    t.dtype = parse_dtype(dtype_json.as_string());
  } catch (Error& e) {
    throw e.file(source).field("tensor \"" + name + "\"");
  }
  uint64_t need = shape_bytes(v.at("shape"), t.dtype, t.shape, source, name);
  auto span = parse_offsets(v.at("data_offsets"), buffer_size, source, name);
  if (span.second - span.first != need)
    throw tensor_error("shape and dtype need " + std::to_string(need) +
                           " bytes but data_offsets span " +
                           std::to_string(span.second - span.first), source, name);
  t.nbytes = size_t(need);
  out.tensors.push_back(std::move(t));
  out.spans.push_back(span);
}

std::map<std::string, std::string> parse_metadata(const Json& v, const std::string& source) {
  if (!v.is_object())
    throw bad_input("\"__metadata__\" must be an object of strings").file(source);
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : v.as_object()) {
    if (!value.is_string())
      throw bad_input("\"__metadata__\" values must be strings").file(source).field("__metadata__." + key);
    out.emplace(key, value.as_string());
  }
  return out;
}

// Sorted by offset, the spans must tile [0, buffer_size): no overlap, no gap, no tail.
void check_tiling(const ParsedHeader& h, uint64_t buffer_size, const std::string& source) {
  std::vector<size_t> order(h.spans.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return h.spans[a] < h.spans[b]; });
  uint64_t pos = 0;
  const std::string* prev = nullptr;
  for (size_t i : order) {
    auto [begin, end] = h.spans[i];
    const std::string& name = h.tensors[i].name;
    if (begin < pos)
      throw tensor_error("data [" + std::to_string(begin) + ", " + std::to_string(end) +
                             ") overlaps tensor \"" + *prev + "\"", source, name);
    if (begin > pos)
      throw tensor_error("gap of " + std::to_string(begin - pos) +
                             " bytes before this tensor's data", source, name);
    pos = end;
    prev = &name;
  }
  if (pos != buffer_size)
    throw bad_input(std::to_string(buffer_size - pos) +
                    " bytes after the last tensor's data are not described by the header")
        .file(source);
}

}  // namespace

ParsedHeader parse_safetensors_header(const uint8_t* bytes, size_t file_size,
                                      const std::string& source) {
  if (file_size < 8)
    throw bad_input("file of " + std::to_string(file_size) +
                    " bytes is too small for a safetensors header").file(source);
  ParsedHeader h;
  h.header_len = read_le64(bytes);
  if (h.header_len < 2 || h.header_len > kMaxSafetensorsHeader || h.header_len > file_size - 8)
    throw bad_input("header length " + std::to_string(h.header_len) +
                    " is out of bounds (2 .. min(100 MB, file size " +
                    std::to_string(file_size) + " - 8))").file(source)
        .hint("not a safetensors file, or it is truncated");
  const uint8_t* text = bytes + 8;
  if (text[0] != '{') throw bad_input("header does not start with '{'").file(source);
  check_utf8(text, size_t(h.header_len), source);
  Json root = Json::parse(std::string(reinterpret_cast<const char*>(text), size_t(h.header_len)),
                          source);
  if (!root.is_object()) throw bad_input("header JSON is not an object").file(source);
  const uint64_t buffer_size = file_size - 8 - h.header_len;
  for (const auto& [name, value] : root.as_object()) {
    if (name == "__metadata__") h.metadata = parse_metadata(value, source);
    else parse_entry(name, value, buffer_size, source, h);
  }
  check_tiling(h, buffer_size, source);
  return h;
}

}  // namespace mg
