#pragma once
// Helpers for the checkpoint store tests: small checkpoint payloads and file surgery.
#include <fstream>
#include <string>

#include "core/atomic_file.h"

namespace mg::test {

// The payload of step `step`: two files whose content depends on the step.
inline void write_payload(const std::string& dir, int64_t step) {
  std::ofstream(dir + "/adapter.safetensors", std::ios::binary)
      << "adapter-" << step << std::string(1000, char('a' + step % 26));
  std::ofstream(dir + "/trainer_state.json") << "{\"step\": " << step << "}\n";
}

// Flips one bit of byte `at` in `path` (size unchanged).
inline void flip_byte(const std::string& path, size_t at) {
  std::string bytes = read_file(path);
  bytes[at] = char(bytes[at] ^ 0x01);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace mg::test
