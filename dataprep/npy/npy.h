#pragma once
// NumPy .npy files (format 1.0/2.0/3.0 read; 1.0 written, data at a 64-byte-aligned
// offset, as numpy.save does). Reading accepts little-endian C-order <f4 / <f8 (and <i8,
// <i4, <i2, <u8, <u4 for code files and body-model tables; <U / |S text for archive
// strings) and rejects everything else with an mg::Error (BadInput) naming the file and
// the header field (truncated or garbled header, big-endian, Fortran order, unsupported
// dtype, data shorter than the shape).
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct NpyArray {
  std::vector<int64_t> shape;
  std::string dtype;          // as in the file: "<f4", "<f8", "<i8", ...
  std::vector<double> data;   // values converted to double, row-major
  int64_t size() const;       // product of shape
};

// The parsed header of an .npy file (checked as read_npy checks it).
struct NpyHeader {
  int major = 0, minor = 0;     // format version: 1.0, 2.0 or 3.0
  std::string dtype;            // "<f4", "<f8", "<i8", "<i4", "<i2", "<u8", "<u4", "<U4", "|S6"
  bool fortran_order = false;   // always false once accepted
  std::vector<int64_t> shape;
  int64_t data_offset = 0;      // byte offset of the first element
  int64_t item_size = 0;        // bytes per element
};
NpyHeader read_npy_header(const std::string& path);

NpyArray read_npy(const std::string& path);
// read_npy of a physical quantity (joint positions in metres, features, statistics):
// an integer array is refused, naming the file and its dtype, instead of having its
// values read as that quantity. `what` names the quantity ("joint positions").
NpyArray read_npy_real(const std::string& path, const std::string& what);
// Float32 view of a floating-point array: converts <f8 to float32 (lossless for
// HumanML3D files, check C-01 of docs/motion-representation.md#checks); an integer array is
// refused as by read_npy_real.
std::vector<float> read_npy_f32(const std::string& path, std::vector<int64_t>* shape = nullptr);

// The same readers over an .npy image held in memory (a member of an .npz archive,
// npz.h); `label` names it in errors, e.g. "clip.npz:poses.npy".
NpyArray parse_npy(std::string bytes, const std::string& label);
// The string of a text array of one element (a 0-d '<U'/'|S' array, as numpy saves a
// Python str or bytes), trailing NULs dropped; UTF-32 decoded to UTF-8.
std::string parse_npy_text(std::string bytes, const std::string& label);

// Writes atomically; dtype "<f4" or "<f8" for floats, "<i8" for write_npy_i64.
void write_npy_f32(const std::string& path, const float* data, const std::vector<int64_t>& shape);
void write_npy_f64(const std::string& path, const double* data, const std::vector<int64_t>& shape);
void write_npy_i64(const std::string& path, const int64_t* data, const std::vector<int64_t>& shape);

}  // namespace mg
