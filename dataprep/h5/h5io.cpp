// H5File: handles, file open/create/close, groups, attributes. Datasets are in
// h5io_datasets.cpp.
#include "dataprep/h5/h5io.h"

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "core/atomic_file.h"
#include "core/strings.h"
#include "core/utf8.h"

namespace mg {

// ---------------------------------------------------------------- handles and errors

H5Handle& H5Handle::operator=(H5Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

bool H5Handle::reset() {
  if (id_ < 0) return true;
  herr_t rc = -1;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: rc = H5Fclose(id_); break;
    case H5I_GROUP: rc = H5Gclose(id_); break;
    case H5I_DATASET: rc = H5Dclose(id_); break;
    case H5I_DATASPACE: rc = H5Sclose(id_); break;
    case H5I_DATATYPE: rc = H5Tclose(id_); break;
    case H5I_ATTR: rc = H5Aclose(id_); break;
    case H5I_GENPROP_LST: rc = H5Pclose(id_); break;
    default: rc = H5Idec_ref(id_) < 0 ? -1 : 0; break;
  }
  id_ = -1;
  return rc >= 0;
}

void silence_hdf5_errors() {
  static const bool no_shutdown_at_exit = [] {
    H5dont_atexit();  // effective only before the library's first use: hence here
    return true;
  }();
  (void)no_shutdown_at_exit;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

namespace {
herr_t keep_innermost(unsigned, const H5E_error2_t* e, void* out) {
  if (e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}

}  // namespace

std::string hdf5_error_reason() {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep_innermost, &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason;
}

Error H5File::error(const std::string& field, const std::string& message) const {
  return bad_input(message).file(display_).field(field);
}

Error hdf5_failure(const std::string& file, const std::string& field, const std::string& what) {
  const std::string reason = hdf5_error_reason();
  // The sec2 driver reports a failed system call as "..., errno = 28, error message = ...".
  const size_t at = reason.find("errno = ");
  const int err = at == std::string::npos ? 0 : std::atoi(reason.c_str() + at + 8);
  Error e = err > 0 ? io_error(what, file, err)
                    : bad_input(reason.empty() ? what : what + " (HDF5: " + reason + ")").file(file);
  if (!field.empty()) e.field(field);
  return e;
}

Error H5File::failure(const std::string& field, const std::string& what) const {
  return hdf5_failure(display_, field, what);
}

// ---------------------------------------------------------------- files

static H5Handle strong_close_fapl() {
  H5Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  return fapl;
}

H5File H5File::create(const std::string& path, const std::string& display) {
  silence_hdf5_errors();
  std::string name = display.empty() ? file_name_of(path) : display;
  H5Handle fapl = strong_close_fapl();
  H5Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(fcpl.get(), 0);  // the root group too
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (id < 0) throw hdf5_failure(name, "", "cannot create HDF5 file");
  return H5File(H5Handle(id), name, true);
}

void write_h5_atomically(const std::string& path, const std::function<void(H5File&)>& body) {
  const std::string display = file_name_of(path);
  write_atomically(path, [&](const std::string& tmp) {
    H5File f = H5File::create(tmp, display);
    body(f);
    f.close();
  });
}

H5File H5File::open(const std::string& path, const std::string& display) {
  silence_hdf5_errors();
  std::string name = display.empty() ? file_name_of(path) : display;
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw bad_input("no such file").file(path).hint("run the stage that writes it first");
  H5Handle fapl = strong_close_fapl();
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  if (id < 0) throw hdf5_failure(path, "", "not a readable HDF5 file");
  return H5File(H5Handle(id), name, false);
}

H5File::~H5File() {
  if (!writable_ || !file_.valid() || std::uncaught_exceptions() == 0) return;
  silence_hdf5_errors();
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file_.get(), H5P_DEFAULT, &handle) < 0 || !handle) return;
  const int sink = ::memfd_create("mg-h5-discarded", MFD_CLOEXEC);
  if (sink < 0) return;
  ::dup2(sink, *static_cast<int*>(handle));  // the real file's descriptor closes here
  ::close(sink);
  file_.reset();
  H5Eclear2(H5E_DEFAULT);
}

void H5File::close() {
  silence_hdf5_errors();
  if (!file_.valid()) return;
  if (H5Fflush(file_.get(), H5F_SCOPE_LOCAL) < 0 || !file_.reset())
    throw hdf5_failure(display_, "", "cannot flush/close HDF5 file");
}

// ---------------------------------------------------------------- structure

bool H5File::exists(const std::string& path) const {
  silence_hdf5_errors();
  if (path.empty() || path == "/") return true;
  // H5Lexists fails (rather than saying false) when a parent is missing: walk down.
  size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    std::string prefix = path.substr(0, pos);
    htri_t ok = H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT);
    if (ok <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  return true;
}

void H5File::create_group(const std::string& path) {
  silence_hdf5_errors();
  if (exists(path)) return;
  ensure_parents(path);
  H5Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl.get(), 0);  // no timestamps: same input, same bytes
  H5Handle g(H5Gcreate2(file_.get(), path.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
  if (!g.valid()) throw failure(path, "cannot create group");
}

void H5File::ensure_parents(const std::string& path) {
  auto slash = path.find_last_of('/');
  if (slash == std::string::npos || slash == 0) return;
  create_group(path.substr(0, slash));
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> H5File::list(const std::string& group) const {
  silence_hdf5_errors();
  H5Handle g = open_object(group);
  std::vector<std::string> names;
  hsize_t idx = 0;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_name, &names) < 0)
    throw failure(group, "cannot list group");
  std::sort(names.begin(), names.end());
  return names;
}

H5Handle H5File::open_object(const std::string& object) const {
  if (!exists(object)) throw error(object, "missing").hint("the file is incomplete or of another kind");
  H5Handle o(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT));
  if (!o.valid()) throw failure(object, "cannot open object");
  return o;
}

H5Handle H5File::open_dataset(const std::string& dataset) const {
  if (!exists(dataset)) throw error(dataset, "missing dataset").hint("the file is incomplete or of another kind");
  H5Handle d(H5Dopen2(file_.get(), dataset.c_str(), H5P_DEFAULT));
  if (!d.valid()) throw failure(dataset, "not a dataset");
  return d;
}

std::vector<int64_t> H5File::shape(const std::string& dataset) const {
  silence_hdf5_errors();
  H5Handle d = open_dataset(dataset);
  H5Handle space(H5Dget_space(d.get()));
  int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw failure(dataset, "cannot read the dataspace");
  std::vector<hsize_t> dims(size_t(rank), 0);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return std::vector<int64_t>(dims.begin(), dims.end());
}

// ---------------------------------------------------------------- attributes

static std::string attr_field(const std::string& object, const std::string& name) {
  return object == "/" ? "@" + name : object + "@" + name;
}

void H5File::write_attr(const std::string& object, const std::string& name, hid_t type,
                        const void* value) {
  silence_hdf5_errors();
  H5Handle o = open_object(object);
  if (H5Aexists(o.get(), name.c_str()) > 0) H5Adelete(o.get(), name.c_str());
  H5Handle space(H5Screate(H5S_SCALAR));
  H5Handle a(H5Acreate2(o.get(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid() || H5Awrite(a.get(), type, value) < 0)
    throw failure(attr_field(object, name), "cannot write attribute");
}

static H5Handle utf8_vlen_string_type() {
  H5Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

void H5File::set_attr(const std::string& object, const std::string& name, const std::string& value) {
  if (!is_valid_utf8(value))  // h5py could not read the file otherwise
    throw error(attr_field(object, name), "not valid UTF-8: \"" + escape_invalid_utf8(value) + "\"");
  H5Handle t = utf8_vlen_string_type();
  const char* p = value.c_str();
  write_attr(object, name, t.get(), &p);
}

void H5File::set_attr(const std::string& object, const std::string& name, int64_t value) {
  write_attr(object, name, H5T_STD_I64LE, &value);
}

void H5File::set_attr(const std::string& object, const std::string& name, double value) {
  write_attr(object, name, H5T_IEEE_F64LE, &value);
}

bool H5File::has_attr(const std::string& object, const std::string& name) const {
  silence_hdf5_errors();
  if (!exists(object)) return false;
  H5Handle o = open_object(object);
  return H5Aexists(o.get(), name.c_str()) > 0;
}

H5Handle H5File::open_attr(const std::string& object, const std::string& name) const {
  silence_hdf5_errors();
  H5Handle o = open_object(object);
  if (H5Aexists(o.get(), name.c_str()) <= 0)
    throw error(attr_field(object, name), "missing attribute").hint("the file is incomplete or of another kind");
  H5Handle a(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT));
  if (!a.valid()) throw failure(attr_field(object, name), "cannot open attribute");
  return a;
}

std::string H5File::attr_string(const std::string& object, const std::string& name) const {
  H5Handle a = open_attr(object, name);
  H5Handle ftype(H5Aget_type(a.get()));
  const std::string field = attr_field(object, name);
  if (H5Tget_class(ftype.get()) != H5T_STRING) throw error(field, "expected a string attribute");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    H5Handle mtype(H5Tcopy(H5T_C_S1));
    H5Tset_size(mtype.get(), H5T_VARIABLE);
    H5Tset_cset(mtype.get(), H5Tget_cset(ftype.get()));
    char* p = nullptr;
    if (H5Aread(a.get(), mtype.get(), &p) < 0) throw failure(field, "cannot read attribute");
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  // Fixed-length string (e.g. numpy bytes written by h5py): strip the NUL padding.
  std::string buf(H5Tget_size(ftype.get()), '\0');
  if (H5Aread(a.get(), ftype.get(), buf.data()) < 0) throw failure(field, "cannot read attribute");
  buf.resize(strnlen(buf.data(), buf.size()));
  return buf;
}

int64_t H5File::attr_int(const std::string& object, const std::string& name) const {
  H5Handle a = open_attr(object, name);
  H5Handle ftype(H5Aget_type(a.get()));
  if (H5Tget_class(ftype.get()) != H5T_INTEGER)
    throw error(attr_field(object, name), "expected an integer attribute");
  int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0)
    throw failure(attr_field(object, name), "cannot read attribute");
  return v;
}

double H5File::attr_double(const std::string& object, const std::string& name) const {
  H5Handle a = open_attr(object, name);
  H5Handle ftype(H5Aget_type(a.get()));
  H5T_class_t cls = H5Tget_class(ftype.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    throw error(attr_field(object, name), "expected a numeric attribute");
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw failure(attr_field(object, name), "cannot read attribute");
  return v;
}

}  // namespace mg
