#pragma once
// NumPy .npz archives (np.savez / np.savez_compressed: a zip of "<key>.npy" members,
// stored or deflated, zip64 as numpy writes them), read with libzip, never extracted to
// disk. Opening checks the whole archive; every failure is an mg::Error (BadInput)
// naming the file and, for a member, "file.npz:key.npy" and the field:
//   - not a zip, truncated, inconsistent central directory, two members of one name
//     (libzip's checks);
//   - a member name that is not a plain "<key>.npy" (a path, "..");
//   - encrypted members, compression other than stored/deflate;
//   - a member that would expand past kMaxNpzMemberBytes, or more than
//     kMaxNpzExpansion times its compressed size once past 64 MiB (a zip bomb);
//   - a CRC mismatch or a short member, then every .npy check (npy.h) of the member.
// docs/formats.md#amass-npz says which members the AMASS reader takes.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dataprep/npy/npy.h"

namespace mg {

constexpr int64_t kMaxNpzMemberBytes = int64_t(4) << 30;
constexpr int64_t kMaxNpzExpansion = 200;

class NpzArchive {
 public:
  explicit NpzArchive(const std::string& path);
  ~NpzArchive();
  NpzArchive(const NpzArchive&) = delete;
  NpzArchive& operator=(const NpzArchive&) = delete;

  const std::string& path() const { return path_; }
  std::vector<std::string> keys() const;   // member names without ".npy", archive order
  bool has(const std::string& key) const;

  // The member `key` ("poses" for poses.npy) as read_npy / read_npy_real / a string;
  // a missing member names the archive and the key.
  NpyArray read(const std::string& key) const;
  NpyArray read_real(const std::string& key, const std::string& what) const;
  // read_real into `values` (resized; its memory reused when large enough: a reader of
  // many files keeps one buffer, which spares the page faults of fresh memory); returns
  // the member's header. A <f8 member is read straight into it.
  NpyHeader read_real_into(const std::string& key, const std::string& what, std::vector<double>& values) const;
  std::string read_text(const std::string& key) const;
  // `key`.npy as "file.npz:key.npy", for messages about its values.
  std::string label(const std::string& key) const;

 private:
  class Member;
  std::string member_bytes(const std::string& key) const;
  std::string path_;
  struct Zip;
  std::unique_ptr<Zip> zip_;
  std::vector<std::string> keys_;
};

}  // namespace mg
