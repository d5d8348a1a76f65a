// .npz archives through libzip (npz.h).
#include "dataprep/npy/npz.h"

#include <zip.h>

#include <algorithm>

#include "core/error.h"
#include "dataprep/npy/npy_header.h"

namespace mg {

struct NpzArchive::Zip {
  zip_t* z = nullptr;
  ~Zip() {
    if (z) zip_discard(z);  // read-only: nothing to write back
  }
};

namespace {

constexpr int64_t kBombFloorBytes = int64_t(64) << 20;

std::string zip_message(int code) {
  zip_error_t e;
  zip_error_init_with_code(&e, code);
  std::string s = zip_error_strerror(&e);
  zip_error_fini(&e);
  return s;
}

// np.savez writes flat "<key>.npy" names; anything else is not its archive, and a name
// that is a path is refused rather than interpreted.
bool plain_member_name(const std::string& n) {
  return n.size() > 4 && n.compare(n.size() - 4, 4, ".npy") == 0 &&
         n.find_first_of("/\\:") == std::string::npos && n.find("..") == std::string::npos &&
         std::none_of(n.begin(), n.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
}

}  // namespace

NpzArchive::NpzArchive(const std::string& path) : path_(path), zip_(std::make_unique<Zip>()) {
  int code = 0;
  zip_->z = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
  if (!zip_->z) {
    if (code == ZIP_ER_NOENT || code == ZIP_ER_OPEN)
      throw bad_input("cannot open: " + zip_message(code)).file(path);
    if (code == ZIP_ER_EXISTS)  // libzip's consistency check finds duplicate names
      throw bad_input("two members have the same name").file(path).field("member");
    throw bad_input("not a readable .npz (zip) archive: " + zip_message(code)).file(path).field("archive")
        .hint("the file is truncated or not written by np.savez");
  }
  const zip_int64_t n = zip_get_num_entries(zip_->z, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    const char* raw = zip_get_name(zip_->z, zip_uint64_t(i), ZIP_FL_ENC_RAW);
    const std::string name = raw ? raw : "";
    if (!plain_member_name(name))
      throw bad_input("member name '" + name + "' is not a plain '<key>.npy'").file(path).field("member")
          .hint("an np.savez archive holds only <key>.npy members");
    keys_.push_back(name.substr(0, name.size() - 4));
  }
}

NpzArchive::~NpzArchive() = default;

std::vector<std::string> NpzArchive::keys() const { return keys_; }

bool NpzArchive::has(const std::string& key) const {
  return std::find(keys_.begin(), keys_.end(), key) != keys_.end();
}

std::string NpzArchive::label(const std::string& key) const { return path_ + ":" + key + ".npy"; }

// One member opened for reading: the entry checks, exact reads, and the end check
// (where libzip compares the CRC and finds excess data).
class NpzArchive::Member {
 public:
  Member(zip_t* z, const std::string& path, const std::string& key, std::string label)
      : label_(std::move(label)) {
    const std::string name = key + ".npy";
    const zip_int64_t index = zip_name_locate(z, name.c_str(), ZIP_FL_ENC_RAW);
    if (index < 0) throw bad_input("no member '" + name + "'").file(path).field(key);
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(z, zip_uint64_t(index), 0, &st) != 0)
      throw bad_input("cannot read the member's entry: " + std::string(zip_strerror(z))).file(label_);
    if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) && st.encryption_method != ZIP_EM_NONE)
      throw bad_input("the member is encrypted").file(label_).field("encryption");
    if (!(st.valid & ZIP_STAT_COMP_METHOD) || (st.comp_method != ZIP_CM_STORE && st.comp_method != ZIP_CM_DEFLATE))
      throw bad_input("compression method " + std::to_string(st.comp_method) +
                      " (np.savez stores, np.savez_compressed deflates)").file(label_).field("compression");
    size_ = int64_t(st.size);
    const int64_t packed = int64_t(st.comp_size);
    if (size_ > kMaxNpzMemberBytes ||
        (size_ > kBombFloorBytes && size_ > kMaxNpzExpansion * std::max<int64_t>(packed, 1)))
      throw bad_input("the member would expand to " + std::to_string(size_) + " bytes from " +
                      std::to_string(packed) + " (refused as a zip bomb)").file(label_).field("size");
    f_ = zip_fopen_index(z, zip_uint64_t(index), 0);
    if (!f_) throw bad_input("cannot open the member: " + std::string(zip_strerror(z))).file(label_);
  }
  ~Member() {
    if (f_) zip_fclose(f_);
  }
  int64_t size() const { return size_; }
  const std::string& label() const { return label_; }

  // Exactly n more bytes into `out`.
  void read(void* out, int64_t n) {
    if (n > size_ - done_)
      throw bad_input("the member ends " + std::to_string(n - (size_ - done_)) + " bytes early").file(label_)
          .field("data").hint("the archive is damaged or truncated");
    char* p = static_cast<char*>(out);
    for (int64_t got = 0; got < n;) {
      const zip_int64_t r = zip_fread(f_, p + got, zip_uint64_t(n - got));
      if (r < 0) fail_inflate();
      if (r == 0)
        throw bad_input("the member holds fewer bytes than its entry says (" + std::to_string(size_) + ")")
            .file(label_).field("size");
      got += r;
    }
    done_ += n;
  }
  // Reads what is left (bytes past the array, if any) and then the end.
  void finish() {
    char buf[4096];
    while (done_ < size_) read(buf, std::min<int64_t>(sizeof buf, size_ - done_));
    const zip_int64_t r = zip_fread(f_, buf, 1);
    if (r < 0) fail_inflate();
    if (r != 0)
      throw bad_input("the member holds more bytes than its entry says (" + std::to_string(size_) + ")")
          .file(label_).field("size");
  }

 private:
  [[noreturn]] void fail_inflate() {
    throw bad_input("cannot inflate the member: " + std::string(zip_file_strerror(f_))).file(label_).field("data")
        .hint("the archive is damaged or truncated");
  }
  std::string label_;
  zip_file_t* f_ = nullptr;
  int64_t size_ = 0, done_ = 0;
};

std::string NpzArchive::member_bytes(const std::string& key) const {
  Member m(zip_->z, path_, key, label(key));
  std::string bytes(size_t(m.size()), '\0');
  m.read(bytes.data(), m.size());
  m.finish();
  return bytes;
}

NpyHeader NpzArchive::read_real_into(const std::string& key, const std::string& what,
                                                std::vector<double>& values) const {
  Member m(zip_->z, path_, key, label(key));
  // The .npy prefix: magic and version (8 bytes), the header length (2 or 4), the header.
  std::string head(10, '\0');
  if (m.size() < 10) throw bad_input("file too short for an .npy header").file(m.label()).field("magic");
  m.read(head.data(), 10);
  const bool long_header = head[6] == 2 || head[6] == 3;
  if (long_header && m.size() >= 12) {
    head.resize(12);
    m.read(&head[10], 2);
  }
  uint32_t hlen = 0;
  for (int k = long_header ? 3 : 1; k >= 0; --k) hlen = (hlen << 8) | static_cast<unsigned char>(head[size_t(8 + k)]);
  if (int64_t(head.size()) + int64_t(hlen) <= m.size()) {
    const size_t at = head.size();
    head.resize(at + hlen);
    m.read(&head[at], hlen);
  }
  const NpyHeader h = npy_detail::parse_header(head, m.size(), m.label());
  npy_detail::require_real(h, m.label(), what);
  int64_t count = 1;
  for (int64_t d : h.shape) count *= d;
  values.resize(size_t(count));
  if (h.dtype == "<f8") {
    m.read(values.data(), count * 8);  // the data block is already the doubles
  } else {
    thread_local std::string raw;
    raw.resize(size_t(count * h.item_size));
    m.read(raw.data(), int64_t(raw.size()));
    npy_detail::decode_values(h, raw.data(), values.data());
  }
  m.finish();
  return h;
}

NpyArray NpzArchive::read(const std::string& key) const { return parse_npy(member_bytes(key), label(key)); }

NpyArray NpzArchive::read_real(const std::string& key, const std::string& what) const {
  NpyArray a;
  const NpyHeader h = read_real_into(key, what, a.data);
  a.shape = h.shape;
  a.dtype = h.dtype;
  return a;
}

std::string NpzArchive::read_text(const std::string& key) const {
  return parse_npy_text(member_bytes(key), label(key));
}

}  // namespace mg
