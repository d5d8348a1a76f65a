// .npy read (format 1.0/2.0/3.0, little-endian C order) and atomic write (format 1.0).
#include "dataprep/npy/npy.h"

#include <cstring>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_writer.h"
#include "core/utf8.h"
#include "dataprep/npy/npy_header.h"

namespace mg {
namespace {

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE float sizes expected");

bool host_is_little_endian() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

struct Loaded {
  NpyHeader header;
  std::string bytes;   // the whole file
};

Loaded from_bytes(std::string bytes, const std::string& label) {
  if (!host_is_little_endian())
    throw internal_error("the .npy reader assumes a little-endian host");
  Loaded l;
  l.bytes = std::move(bytes);
  l.header = npy_detail::parse_header(l.bytes, int64_t(l.bytes.size()), label);
  return l;
}

Loaded load(const std::string& path) { return from_bytes(read_file(path), path); }

bool is_text(const std::string& dtype) { return dtype[0] == '|' || dtype[1] == 'U'; }

void require_numeric(const NpyHeader& h, const std::string& path) {
  if (is_text(h.dtype))
    throw bad_input("a text array (dtype " + h.dtype + "), expected numbers").file(path).field("dtype");
}

void require_floating(const NpyHeader& h, const std::string& path, const std::string& what) {
  if (h.dtype != "<f4" && h.dtype != "<f8")
    throw bad_input(what + " must be float32 or float64, got dtype " + h.dtype).file(path).field("dtype")
        .hint("an integer array is not a measurement: convert it with numpy (astype(np.float32)) "
              "if its values really are in the expected units");
}

int64_t element_count(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

// Converts the n elements at `src` (dtype `dt`) to T.
template <class T>
void convert_block(const std::string& dt, const char* src, int64_t n, T* out) {
  auto each = [&](auto proto) {
    using S = decltype(proto);
    for (int64_t i = 0; i < n; ++i) {
      S v;
      std::memcpy(&v, src + i * int64_t(sizeof(S)), sizeof(S));
      out[i] = static_cast<T>(v);
    }
  };
  if (dt == "<f4") each(float{});
  else if (dt == "<f8") each(double{});
  else if (dt == "<i8") each(int64_t{});
  else if (dt == "<i4") each(int32_t{});
  else if (dt == "<i2") each(int16_t{});
  else if (dt == "<u8") each(uint64_t{});
  else if (dt == "<u4") each(uint32_t{});
  else throw internal_error("npy: dtype " + dt + " passed the header check");
}

template <class T>
void convert(const Loaded& l, T* out) {
  convert_block(l.header.dtype, l.bytes.data() + l.header.data_offset, element_count(l.header.shape), out);
}

NpyArray array_of(const Loaded& l, const std::string& path) {
  require_numeric(l.header, path);
  NpyArray a;
  a.shape = l.header.shape;
  a.dtype = l.header.dtype;
  a.data.resize(size_t(element_count(a.shape)));
  convert(l, a.data.data());
  return a;
}

void write_npy(const std::string& path, const std::string& dtype, const void* data,
               size_t item_size, const std::vector<int64_t>& shape) {
  if (!host_is_little_endian())
    throw internal_error("the .npy writer assumes a little-endian host");
  for (int64_t d : shape)
    if (d < 0) throw internal_error("write_npy: negative dimension for " + path);
  const std::string header = npy_detail::format_header(dtype, shape);
  const size_t bytes = size_t(element_count(shape)) * item_size;
  write_atomically(path, [&](const std::string& tmp) {
    FileWriter f(tmp);
    f.write(header);
    f.write(data, bytes);
    f.close();
  });
}

}  // namespace

namespace npy_detail {

void require_real(const NpyHeader& h, const std::string& label, const std::string& what) {
  require_floating(h, label, what);
}

void decode_values(const NpyHeader& h, const char* data, double* out) {
  convert_block(h.dtype, data, element_count(h.shape), out);
}

}  // namespace npy_detail

int64_t NpyArray::size() const { return element_count(shape); }

NpyHeader read_npy_header(const std::string& path) { return load(path).header; }

NpyArray read_npy(const std::string& path) { return array_of(load(path), path); }

NpyArray read_npy_real(const std::string& path, const std::string& what) {
  Loaded l = load(path);
  require_floating(l.header, path, what);
  return array_of(l, path);
}

std::vector<float> read_npy_f32(const std::string& path, std::vector<int64_t>* shape) {
  Loaded l = load(path);
  require_floating(l.header, path, "a floating-point array");
  std::vector<float> out(size_t(element_count(l.header.shape)));
  convert(l, out.data());
  if (shape) *shape = l.header.shape;
  return out;
}

NpyArray parse_npy(std::string bytes, const std::string& label) {
  return array_of(from_bytes(std::move(bytes), label), label);
}

std::string parse_npy_text(std::string bytes, const std::string& label) {
  Loaded l = from_bytes(std::move(bytes), label);
  const NpyHeader& h = l.header;
  if (!is_text(h.dtype))
    throw bad_input("expected a text array, got dtype " + h.dtype).file(label).field("dtype");
  if (element_count(h.shape) != 1)
    throw bad_input("expected one string, got " + std::to_string(element_count(h.shape)))
        .file(label).field("shape");
  const char* p = l.bytes.data() + h.data_offset;
  std::string out;
  if (h.dtype[0] == '|') {
    out.assign(p, size_t(h.item_size));
  } else {
    for (int64_t i = 0; i < h.item_size / 4; ++i) {
      uint32_t c;
      std::memcpy(&c, p + 4 * i, 4);
      if (c == 0) break;
      if (c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF))
        throw bad_input("not a Unicode code point in the string").file(label).field("data");
      append_utf8(out, c);
    }
  }
  return out.substr(0, out.find('\0'));
}

void write_npy_f32(const std::string& path, const float* data, const std::vector<int64_t>& shape) {
  write_npy(path, "<f4", data, 4, shape);
}
void write_npy_f64(const std::string& path, const double* data, const std::vector<int64_t>& shape) {
  write_npy(path, "<f8", data, 8, shape);
}
void write_npy_i64(const std::string& path, const int64_t* data, const std::vector<int64_t>& shape) {
  write_npy(path, "<i8", data, 8, shape);
}

}  // namespace mg
