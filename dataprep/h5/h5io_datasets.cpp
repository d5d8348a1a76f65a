// H5File: numeric and string datasets (write chunked/compressed, read with checks).
#include <algorithm>
#include <numeric>

#include "core/utf8.h"
#include "dataprep/h5/h5io.h"

namespace mg {

namespace {

// Memory (native) and file (little-endian, portable) types per element type.
template <typename T> struct H5Types;
template <> struct H5Types<float> {
  static hid_t mem() { return H5T_NATIVE_FLOAT; }
  static hid_t file() { return H5T_IEEE_F32LE; }
  static constexpr bool is_float = true;
};
template <> struct H5Types<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr bool is_float = true;
};
template <> struct H5Types<int16_t> {
  static hid_t mem() { return H5T_NATIVE_INT16; }
  static hid_t file() { return H5T_STD_I16LE; }
  static constexpr bool is_float = false;
};
template <> struct H5Types<int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr bool is_float = false;
};
template <> struct H5Types<int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr bool is_float = false;
};
template <> struct H5Types<uint8_t> {
  static hid_t mem() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
  static constexpr bool is_float = false;
};

int64_t product(const std::vector<int64_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), int64_t(1), std::multiplies<int64_t>());
}

std::string rows_message(int64_t got, int64_t want, const std::string& expectation,
                         const char* what) {
  std::string s = "has " + std::to_string(got) + " " + what + ", expected ";
  if (!expectation.empty()) s += expectation + " = ";
  return s + std::to_string(want);
}

// Dataset creation properties: chunk along rows (~1 MiB) when large or compressed.
H5Handle creation_plist(const std::vector<hsize_t>& dims, size_t elem_size,
                        const H5WriteOptions& opts) {
  H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl.get(), 0);  // no timestamps: same input, same bytes
  int64_t elements = 1;
  for (hsize_t d : dims) elements *= int64_t(d);
  bool chunked = elements > 0 && (elements >= opts.chunk_threshold || opts.gzip > 0);
  if (!chunked) return dcpl;
  std::vector<hsize_t> chunk = dims;
  hsize_t row_bytes = elem_size;
  for (size_t i = 1; i < dims.size(); ++i) row_bytes *= dims[i];
  chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (hsize_t(1) << 20) / row_bytes));
  H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data());
  if (opts.gzip > 0) {
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), unsigned(std::min(opts.gzip, 9)));
  }
  return dcpl;
}

}  // namespace

// ---------------------------------------------------------------- numeric write

void H5File::write_raw(const std::string& dataset, const void* data, hid_t file_type,
                       hid_t mem_type, const std::vector<int64_t>& shape,
                       const H5WriteOptions& opts) {
  silence_hdf5_errors();
  if (shape.empty() || shape.size() > 2) throw internal_error("h5: rank must be 1 or 2: " + dataset);
  if (exists(dataset)) throw internal_error("h5: dataset written twice: " + dataset);
  ensure_parents(dataset);
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  H5Handle space(H5Screate_simple(int(dims.size()), dims.data(), nullptr));
  H5Handle dcpl = creation_plist(dims, H5Tget_size(file_type), opts);
  H5Handle d(H5Dcreate2(file_.get(), dataset.c_str(), file_type, space.get(), H5P_DEFAULT,
                        dcpl.get(), H5P_DEFAULT));
  if (!d.valid()) throw failure(dataset, "cannot create dataset");
  if (product(shape) == 0) return;  // nothing to write; HDF5 wants a buffer otherwise
  if (H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw failure(dataset, "cannot write dataset");
}

template <typename T>
void H5File::write(const std::string& dataset, const T* data, const std::vector<int64_t>& shape,
                   const H5WriteOptions& opts) {
  write_raw(dataset, data, H5Types<T>::file(), H5Types<T>::mem(), shape, opts);
}

template <typename T>
void H5File::write(const std::string& dataset, const std::vector<T>& data,
                   const std::vector<int64_t>& shape, const H5WriteOptions& opts) {
  std::vector<int64_t> s = shape.empty() ? std::vector<int64_t>{int64_t(data.size())} : shape;
  if (product(s) != int64_t(data.size()))
    throw internal_error("h5: " + dataset + ": shape does not match " +
                         std::to_string(data.size()) + " elements");
  write(dataset, data.data(), s, opts);
}

// ---------------------------------------------------------------- numeric read

// Reads rows [begin, begin+count) (count < 0: all) into `out`, checking the type class
// (no float <-> integer conversion) and that integers are not narrowed.
void H5File::read_raw(const std::string& dataset, void* out, hid_t mem_type, bool is_float,
                      size_t mem_size, int64_t begin, int64_t count) const {
  H5Handle d = open_dataset(dataset);
  H5Handle ftype(H5Dget_type(d.get()));
  H5T_class_t cls = H5Tget_class(ftype.get());
  if (is_float && cls != H5T_FLOAT) throw error(dataset, "expected a floating-point dataset");
  if (!is_float && cls != H5T_INTEGER) throw error(dataset, "expected an integer dataset");
  if (!is_float && H5Tget_size(ftype.get()) > mem_size)
    throw error(dataset, "integer dataset of " + std::to_string(8 * H5Tget_size(ftype.get())) +
                             " bits, expected at most " + std::to_string(8 * mem_size));
  H5Handle fspace(H5Dget_space(d.get()));
  int rank = H5Sget_simple_extent_ndims(fspace.get());
  std::vector<hsize_t> dims(size_t(std::max(rank, 0)), 0);
  H5Sget_simple_extent_dims(fspace.get(), dims.data(), nullptr);
  if (count < 0) {
    int64_t n = 1;
    for (hsize_t x : dims) n *= int64_t(x);
    if (n == 0) return;
    if (H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
      throw failure(dataset, "cannot read dataset");
    return;
  }
  if (rank < 1 || begin < 0 || begin + count > int64_t(dims[0]))
    throw error(dataset, "rows [" + std::to_string(begin) + ", " + std::to_string(begin + count) +
                             ") out of range (" + std::to_string(rank < 1 ? 0 : dims[0]) + " rows)");
  if (count == 0) return;
  std::vector<hsize_t> start(dims.size(), 0), extent = dims;
  start[0] = hsize_t(begin);
  extent[0] = hsize_t(count);
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, extent.data(), nullptr);
  H5Handle mspace(H5Screate_simple(int(extent.size()), extent.data(), nullptr));
  if (H5Dread(d.get(), mem_type, mspace.get(), fspace.get(), H5P_DEFAULT, out) < 0)
    throw failure(dataset, "cannot read dataset rows");
}

template <typename T>
std::vector<T> H5File::read(const std::string& dataset, std::vector<int64_t>* shape_out) const {
  silence_hdf5_errors();
  std::vector<int64_t> s = shape(dataset);
  std::vector<T> out(size_t(product(s)));
  read_raw(dataset, out.data(), H5Types<T>::mem(), H5Types<T>::is_float, sizeof(T), 0, -1);
  if (shape_out) *shape_out = s;
  return out;
}

template <typename T>
std::vector<T> H5File::read_1d(const std::string& dataset, int64_t expected_rows,
                               const std::string& expectation) const {
  std::vector<int64_t> s;
  std::vector<T> out = read<T>(dataset, &s);
  if (s.size() != 1) throw error(dataset, "is " + std::to_string(s.size()) + "-D, expected 1-D");
  if (expected_rows >= 0 && s[0] != expected_rows)
    throw error(dataset, rows_message(s[0], expected_rows, expectation, "rows"));
  return out;
}

template <typename T>
std::vector<T> H5File::read_2d(const std::string& dataset, int64_t expected_rows,
                               int64_t expected_cols, int64_t* rows,
                               const std::string& expectation) const {
  std::vector<int64_t> s = shape(dataset);
  if (s.size() != 2) throw error(dataset, "is " + std::to_string(s.size()) + "-D, expected 2-D");
  if (expected_rows >= 0 && s[0] != expected_rows)
    throw error(dataset, rows_message(s[0], expected_rows, expectation, "rows"));
  if (expected_cols >= 0 && s[1] != expected_cols)
    throw error(dataset, rows_message(s[1], expected_cols, "", "columns"));
  if (rows) *rows = s[0];
  return read<T>(dataset);
}

template <typename T>
std::vector<T> H5File::read_rows(const std::string& dataset, int64_t begin, int64_t count) const {
  silence_hdf5_errors();
  std::vector<int64_t> s = shape(dataset);
  int64_t row_elems = 1;
  for (size_t i = 1; i < s.size(); ++i) row_elems *= s[i];
  std::vector<T> out(size_t(std::max<int64_t>(count, 0) * row_elems));
  read_raw(dataset, out.data(), H5Types<T>::mem(), H5Types<T>::is_float, sizeof(T), begin,
           std::max<int64_t>(count, 0));
  return out;
}

// ---------------------------------------------------------------- strings

void H5File::write_strings(const std::string& dataset, const std::vector<std::string>& values,
                           const H5WriteOptions& opts) {
  silence_hdf5_errors();
  if (exists(dataset)) throw internal_error("h5: dataset written twice: " + dataset);
  for (size_t i = 0; i < values.size(); ++i)  // h5py could not read the file otherwise
    if (!is_valid_utf8(values[i]))
      throw error(dataset, "not valid UTF-8: \"" + escape_invalid_utf8(values[i]) + "\"").row(int64_t(i));
  ensure_parents(dataset);
  H5Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  std::vector<hsize_t> dims{hsize_t(values.size())};
  H5Handle space(H5Screate_simple(1, dims.data(), nullptr));
  H5Handle dcpl = creation_plist(dims, sizeof(char*), opts);
  H5Handle d(H5Dcreate2(file_.get(), dataset.c_str(), type.get(), space.get(), H5P_DEFAULT,
                        dcpl.get(), H5P_DEFAULT));
  if (!d.valid()) throw failure(dataset, "cannot create dataset");
  if (values.empty()) return;
  std::vector<const char*> ptrs(values.size());
  for (size_t i = 0; i < values.size(); ++i) ptrs[i] = values[i].c_str();
  if (H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    throw failure(dataset, "cannot write dataset");
}

std::vector<std::string> H5File::read_strings(const std::string& dataset, int64_t expected_rows,
                                              const std::string& expectation) const {
  silence_hdf5_errors();
  H5Handle d = open_dataset(dataset);
  H5Handle ftype(H5Dget_type(d.get()));
  if (H5Tget_class(ftype.get()) != H5T_STRING || H5Tis_variable_str(ftype.get()) <= 0)
    throw error(dataset, "expected a variable-length string dataset");
  std::vector<int64_t> s = shape(dataset);
  if (s.size() != 1) throw error(dataset, "is " + std::to_string(s.size()) + "-D, expected 1-D");
  if (expected_rows >= 0 && s[0] != expected_rows)
    throw error(dataset, rows_message(s[0], expected_rows, expectation, "rows"));
  std::vector<std::string> out(static_cast<size_t>(s[0]));
  if (out.empty()) return out;
  H5Handle mtype(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype.get(), H5T_VARIABLE);
  H5Tset_cset(mtype.get(), H5Tget_cset(ftype.get()));  // HDF5 won't convert between csets
  std::vector<char*> ptrs(out.size(), nullptr);
  if (H5Dread(d.get(), mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    throw failure(dataset, "cannot read dataset");
  for (size_t i = 0; i < out.size(); ++i) out[i] = ptrs[i] ? ptrs[i] : "";
  H5Handle space(H5Dget_space(d.get()));
  H5Dvlen_reclaim(mtype.get(), space.get(), H5P_DEFAULT, ptrs.data());
  return out;
}

// ---------------------------------------------------------------- instantiations

#define MG_H5_INSTANTIATE(T)                                                                  \
  template void H5File::write<T>(const std::string&, const std::vector<T>&,                   \
                                 const std::vector<int64_t>&, const H5WriteOptions&);         \
  template void H5File::write<T>(const std::string&, const T*, const std::vector<int64_t>&,   \
                                 const H5WriteOptions&);                                      \
  template std::vector<T> H5File::read<T>(const std::string&, std::vector<int64_t>*) const;   \
  template std::vector<T> H5File::read_1d<T>(const std::string&, int64_t,                     \
                                             const std::string&) const;                       \
  template std::vector<T> H5File::read_2d<T>(const std::string&, int64_t, int64_t, int64_t*,  \
                                             const std::string&) const;                       \
  template std::vector<T> H5File::read_rows<T>(const std::string&, int64_t, int64_t) const;

MG_H5_INSTANTIATE(float)
MG_H5_INSTANTIATE(double)
MG_H5_INSTANTIATE(int16_t)
MG_H5_INSTANTIATE(int32_t)
MG_H5_INSTANTIATE(int64_t)
MG_H5_INSTANTIATE(uint8_t)
#undef MG_H5_INSTANTIATE

}  // namespace mg
