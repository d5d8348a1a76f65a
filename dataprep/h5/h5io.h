#pragma once
// A small RAII layer over the HDF5 C API for the project's files (motions.h5, codes.h5,
// instructions.h5). It does four things the raw API does not:
//   - owns every hid_t (closed in destructors, files with H5F_CLOSE_STRONG), on error
//     paths too: see ~H5File for a writer abandoned on a full disk;
//   - silences HDF5's default error printing to stderr and turns every failure into an
//     mg::Error (BadInput) naming the file and the dataset, with HDF5's innermost reason;
//   - writes portable little-endian types (h5py / h5dump read them as numpy dtypes),
//     chunked + optionally gzip-compressed above a size threshold;
//   - reads with type-class and shape checks ("motions.h5: /offsets: has 12 rows,
//     expected ids+1 = 13").
//
// Paths inside the file are absolute ("/captions/text"); parent groups are created on
// write. Element types: float, double, int16_t, int32_t, int64_t, uint8_t.
// Threading: one H5File per thread at a time; the HDF5 library (thread-safe build) is
// serialised internally, so concurrent use brings no speed-up.
//
//   H5File f = H5File::create(tmp, "motions.h5");
//   f.set_attr("/", "format", "motiongpt.motions");
//   f.write("/offsets", offsets);                      // 1-D
//   f.write("/features", feats, {rows, 263});             // chunked when large
//   ...
//   H5File r = H5File::open(path);
//   auto off = r.read_1d<int64_t>("/offsets", ids.size() + 1, "ids+1");
#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"

namespace mg {

// Owns one HDF5 identifier; closes it with the matching H5*close on destruction.
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(hid_t id) : id_(id) {}
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  H5Handle& operator=(H5Handle&& o) noexcept;
  ~H5Handle() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; returns false when HDF5 reports a failure (e.g. a file flush error).
  bool reset();

 private:
  hid_t id_ = -1;
};

struct H5WriteOptions {
  // Datasets with at least this many elements are chunked (~1 MiB chunks along rows).
  int64_t chunk_threshold = 1 << 16;
  int gzip = 0;  // 0 = no compression, 1..9 = deflate level (chunked datasets only)
};

// Turns off HDF5's automatic error printing for the calling thread (the thread-safe
// library keeps this setting per thread). Every H5File method calls it; call it yourself
// before using the raw C API on another thread. The first call also tells HDF5 not to
// shut itself down at exit (H5dont_atexit), see ~H5File.
void silence_hdf5_errors();
// The innermost description on the calling thread's HDF5 error stack ("file signature
// not found"), then clears the stack. Empty when HDF5 recorded nothing.
std::string hdf5_error_reason();
// The mg::Error for a failed HDF5 call on `file` (its display name) and `field`: what
// was tried and HDF5's innermost reason. When that reason is a failed system call (a
// full disk, a file-size limit), it is that call's io_error: exit 2, the same message
// and hint as any other write in any stage.
Error hdf5_failure(const std::string& file, const std::string& field, const std::string& what);

class H5File {
 public:
  // Creates (truncating) `path` for writing. `display` names the file in errors
  // (default: the path's file name — write_atomically's tmp path would confuse users).
  static H5File create(const std::string& path, const std::string& display = "");
  // Opens an existing file read-only; a missing or non-HDF5 file is an mg::Error.
  static H5File open(const std::string& path, const std::string& display = "");

  H5File(H5File&&) = default;
  H5File& operator=(H5File&&) = default;
  // Closes silently; call close() on the writing path. A file being written that is
  // destroyed by an exception (a failed write: the disk is full) is being discarded:
  // its last flush goes to an anonymous memory file instead of the disk, so that the
  // close succeeds. (HDF5 1.10 frees a file whose close fails but keeps its id, and
  // its shutdown at exit then crashes on it; where even the memory file cannot take
  // the flush (a file-size rlimit), HDF5's shutdown at exit is off: the process ends
  // cleanly, the operating system closes the rest.)
  ~H5File();
  // Flushes and closes; throws mg::Error when HDF5 fails to flush (disk full ...).
  void close();

  const std::string& display() const { return display_; }
  hid_t id() const { return file_.get(); }

  // ---- structure
  bool exists(const std::string& path) const;   // group or dataset (parents checked)
  void create_group(const std::string& path);   // with parents; no-op if present
  std::vector<std::string> list(const std::string& group) const;  // member names, sorted
  std::vector<int64_t> shape(const std::string& dataset) const;

  // ---- numeric datasets. `shape` empty = 1-D of data.size(); otherwise its product
  // must equal data.size() (rank 1 or 2).
  template <typename T>
  void write(const std::string& dataset, const std::vector<T>& data,
             const std::vector<int64_t>& shape = {}, const H5WriteOptions& opts = {});
  template <typename T>
  void write(const std::string& dataset, const T* data, const std::vector<int64_t>& shape,
             const H5WriteOptions& opts = {});
  // Reads the whole dataset (any rank); `shape` receives its extent.
  template <typename T>
  std::vector<T> read(const std::string& dataset, std::vector<int64_t>* shape = nullptr) const;
  // 1-D with a row count check: expected_rows < 0 skips it; `expectation` says where the
  // number comes from ("ids+1").
  template <typename T>
  std::vector<T> read_1d(const std::string& dataset, int64_t expected_rows = -1,
                         const std::string& expectation = "") const;
  // 2-D with checks on rows and/or columns (negative = unchecked); `rows` gets the count.
  template <typename T>
  std::vector<T> read_2d(const std::string& dataset, int64_t expected_rows,
                         int64_t expected_cols, int64_t* rows = nullptr,
                         const std::string& expectation = "") const;
  // Rows [begin, begin+count) of a 1-D or 2-D dataset (hyperslab; no whole-file read).
  template <typename T>
  std::vector<T> read_rows(const std::string& dataset, int64_t begin, int64_t count) const;

  // ---- vlen UTF-8 string datasets (1-D); a value (or string attribute) that is not
  // valid UTF-8 is an mg::Error naming the dataset and row: h5py could not read it
  void write_strings(const std::string& dataset, const std::vector<std::string>& values,
                     const H5WriteOptions& opts = {});
  std::vector<std::string> read_strings(const std::string& dataset, int64_t expected_rows = -1,
                                        const std::string& expectation = "") const;

  // ---- scalar attributes on a group or dataset ("/" = the root)
  void set_attr(const std::string& object, const std::string& name, const std::string& value);
  void set_attr(const std::string& object, const std::string& name, const char* value) {
    set_attr(object, name, std::string(value));
  }
  void set_attr(const std::string& object, const std::string& name, int64_t value);
  void set_attr(const std::string& object, const std::string& name, int value) {
    set_attr(object, name, int64_t(value));
  }
  void set_attr(const std::string& object, const std::string& name, double value);
  bool has_attr(const std::string& object, const std::string& name) const;
  // Readers throw mg::Error naming the attribute when missing or of another type class.
  std::string attr_string(const std::string& object, const std::string& name) const;
  int64_t attr_int(const std::string& object, const std::string& name) const;
  double attr_double(const std::string& object, const std::string& name) const;

  // An mg::Error (BadInput) naming this file and `field` (dataset or attribute), for
  // the callers' own checks: throw f.error("/offsets", "not monotone").row(7);
  Error error(const std::string& field, const std::string& message) const;
  // hdf5_failure for this file: after an HDF5 call on `field` failed.
  Error failure(const std::string& field, const std::string& what) const;

 private:
  H5File(H5Handle file, std::string display, bool writable)
      : file_(std::move(file)), display_(std::move(display)), writable_(writable) {}
  H5Handle open_dataset(const std::string& dataset) const;
  H5Handle open_object(const std::string& object) const;
  H5Handle open_attr(const std::string& object, const std::string& name) const;
  void ensure_parents(const std::string& path);
  void write_raw(const std::string& dataset, const void* data, hid_t file_type, hid_t mem_type,
                 const std::vector<int64_t>& shape, const H5WriteOptions& opts);
  void read_raw(const std::string& dataset, void* out, hid_t mem_type, bool is_float,
                size_t mem_size, int64_t begin, int64_t count) const;
  void write_attr(const std::string& object, const std::string& name, hid_t type, const void* value);

  H5Handle file_;
  std::string display_;
  bool writable_ = false;
};

// Writes `path` through write_atomically (core/atomic_file.h): `body` fills a file
// created at the temporary path, named in errors by `path`'s file name; it is closed and
// renamed into place only when everything succeeded.
void write_h5_atomically(const std::string& path, const std::function<void(H5File&)>& body);

}  // namespace mg
