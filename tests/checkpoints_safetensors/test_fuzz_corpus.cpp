// Replays the libFuzzer corpus (tests/checkpoints_safetensors/corpus, grown by
// checkpoints/safetensors/fuzz) as a regression test: every input is either rejected
// with a BadInput error or parsed into a table whose spans tile the data buffer.
// Hand-written seeds say what they expect in their name: valid-* parse, bad-* fail.
#include <gtest/gtest.h>

#include <filesystem>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

// True if accepted (and then checks the table), false if rejected cleanly.
bool parse_checked(const std::string& bytes, const std::string& name) {
  // An exactly-sized heap copy, so a sanitizer build flags any read past the end.
  std::vector<uint8_t> buf(bytes.begin(), bytes.end());
  try {
    ParsedHeader h = parse_safetensors_header(buf.data(), buf.size(), name);
    EXPECT_EQ(h.tensors.size(), h.spans.size()) << name;
    uint64_t total = 0;
    for (size_t i = 0; i < h.spans.size(); ++i) {
      EXPECT_LE(h.spans[i].first, h.spans[i].second) << name;
      EXPECT_LE(h.data_start() + h.spans[i].second, buf.size()) << name;
      EXPECT_EQ(h.tensors[i].nbytes, h.spans[i].second - h.spans[i].first) << name;
      EXPECT_EQ(uint64_t(h.tensors[i].numel()) * dtype_size(h.tensors[i].dtype), h.tensors[i].nbytes);
      total += h.tensors[i].nbytes;
    }
    EXPECT_EQ(h.data_start() + total, buf.size()) << name;
    return true;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << name << ": " << e.what();
    EXPECT_EQ(e.file_path(), name) << e.what();
    return false;
  }
}

TEST(SafetensorsFuzzCorpus, Replay) {
  const fs::path dir = fs::path(test::source_dir()) / "tests/checkpoints_safetensors/corpus";
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  size_t files = 0, accepted = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const std::string bytes = read_file(entry.path().string());
    bool ok = parse_checked(bytes, name);
    ++files;
    accepted += ok;
    if (name.rfind("valid-", 0) == 0) {
      EXPECT_TRUE(ok) << name;
    }
    if (name.rfind("bad-", 0) == 0) {
      EXPECT_FALSE(ok) << name;
    }
    // The mmap path agrees with the in-memory parser.
    bool opened = true;
    try {
      SafetensorsFile::open(entry.path().string());
    } catch (const Error&) {
      opened = false;
    }
    EXPECT_EQ(opened, ok) << name;
  }
  EXPECT_GE(files, 20u);
  EXPECT_GE(accepted, 3u);
}

}  // namespace
}  // namespace mg
