#pragma once
// Helpers for the safetensors tests: hand-assembled files (header text + data bytes),
// so hostile headers can be written byte by byte, independent of our writer.
#include <cstdint>
#include <fstream>
#include <string>

namespace mg::test {

// 8-byte little-endian length `n` + header text + data; `n` may lie about the header.
inline std::string safetensors_bytes_n(uint64_t n, const std::string& header,
                                       const std::string& data = "") {
  std::string out(8, '\0');
  for (int i = 0; i < 8; ++i) out[i] = char((n >> (8 * i)) & 0xFF);
  return out + header + data;
}

// A well-formed framing: the length field is the header's size.
inline std::string safetensors_bytes(const std::string& header, const std::string& data = "") {
  return safetensors_bytes_n(header.size(), header, data);
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

}  // namespace mg::test
