// libFuzzer entry point for the safetensors header parser. Any input must either be
// rejected with mg::Error or yield a table whose spans lie inside the input; ASan
// catches every out-of-bounds read, UBSan every overflow, and the checks below trap on a
// table that would let a caller read outside the file.
//
// Build and run (corpus: tests/checkpoints_safetensors/corpus, replayed by
// test_checkpoints_safetensors as a regression test):
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 \
//       -DCMAKE_CXX_COMPILER=clang++-14 -DMOTIONGPT_FUZZ=ON -DMOTIONGPT_BUILD_TESTS=OFF
//   cmake --build build-fuzz --target fuzz_safetensors_header
//   mkdir -p /tmp/st-corpus && build-fuzz/checkpoints/safetensors/fuzz/fuzz_safetensors_header \
//       -dict=checkpoints/safetensors/fuzz/safetensors.dict -max_total_time=300 \
//       /tmp/st-corpus tests/checkpoints_safetensors/corpus
#include <cstddef>
#include <cstdint>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

// Reads every byte of every span, so a span past the input is an ASan report.
void verify_table(const mg::ParsedHeader& h, const uint8_t* data, size_t size) {
  check(h.tensors.size() == h.spans.size());
  check(h.header_len >= 2 && h.data_start() <= size);
  const uint8_t* buffer = data + h.data_start();
  const uint64_t buffer_size = size - h.data_start();
  uint64_t total = 0;
  volatile uint8_t sink = 0;
  for (size_t i = 0; i < h.spans.size(); ++i) {
    auto [begin, end] = h.spans[i];
    check(begin <= end && end <= buffer_size);
    check(h.tensors[i].nbytes == end - begin);
    check(uint64_t(h.tensors[i].numel()) * mg::dtype_size(h.tensors[i].dtype) == end - begin);
    for (uint64_t k = begin; k < end; ++k) sink = sink + buffer[k];
    total += end - begin;
  }
  check(total == buffer_size);  // the spans tile the buffer
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    mg::ParsedHeader h = mg::parse_safetensors_header(data, size, "fuzz-input");
    verify_table(h, data, size);
  } catch (const mg::Error& e) {
    check(e.kind() == mg::ErrorKind::BadInput);  // hostile bytes are bad input, not a bug
  }
  return 0;
}
