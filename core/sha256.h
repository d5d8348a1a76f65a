#pragma once
// SHA-256 (FIPS 180-4), used for input hashes in every output file and for checkpoint
// manifests. Streaming: feed bytes with update(), read the digest once with hex().
#include <cstddef>
#include <cstdint>
#include <string>

namespace mg {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, size_t size);
  void update(const std::string& s) { update(s.data(), s.size()); }
  // Finalizes; the object must not be updated afterwards.
  std::string hex();

 private:
  void compress(const uint8_t* block);
  uint32_t h_[8];
  uint8_t buffer_[64];
  size_t buffered_ = 0;
  uint64_t total_ = 0;
};

std::string sha256_hex(const std::string& bytes);
// Hash of a file's content; throws mg::Error (BadInput) naming the file if unreadable.
std::string sha256_file(const std::string& path);

}  // namespace mg
