#pragma once
// SHA-256 (FIPS 180-4), used for input hashes in every output file and for checkpoint
// manifests. Streaming: feed bytes with update(), read the digest once with hex().
// The digest is OpenSSL's (libcrypto), which uses the CPU's SHA extensions where present.
#include <cstddef>
#include <cstdint>
#include <string>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX

namespace mg {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, size_t size);
  void update(const std::string& s) { update(s.data(), s.size()); }
  // Finalizes; the object must not be updated afterwards.
  std::string hex();

 private:
  evp_md_ctx_st* ctx_;
};

std::string sha256_hex(const std::string& bytes);
// Hash of a file's content, read afresh (no cache: checkpoint verification relies on
// that); throws mg::Error (BadInput) naming the file if unreadable. Inputs of a stage
// are hashed through cached_sha256_file (core/file_digest_cache.h) instead.
std::string sha256_file(const std::string& path);

}  // namespace mg
