// Malformed and hostile files: each must give an mg::Error (BadInput) that names the
// file (and the tensor where there is one) — never a crash or an out-of-bounds read.
#include <gtest/gtest.h>

#include <filesystem>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"
#include "tests/checkpoints_safetensors/st_test_util.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// Opens `bytes` as a file and expects a BadInput error whose text contains `needle`
// and the file's path; returns the message.
std::string expect_rejected(const std::string& bytes, const std::string& needle) {
  test::TempDir tmp("hostile");
  const std::string path = tmp / "bad.safetensors";
  test::write_bytes(path, bytes);
  try {
    SafetensorsFile::open(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << needle;
    EXPECT_EQ(e.file_path(), path) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted a bad file, expected: " << needle;
  return "";
}

std::string entry(const std::string& dtype, const std::string& shape, const std::string& offs) {
  return "{\"dtype\":\"" + dtype + "\",\"shape\":" + shape + ",\"data_offsets\":" + offs + "}";
}

const std::string k8(8, 'x');

TEST(SafetensorsHostile, LengthField) {
  expect_rejected("", "too small");
  expect_rejected("abc", "too small");
  expect_rejected(test::safetensors_bytes_n(0, "{}"), "out of bounds");
  expect_rejected(test::safetensors_bytes_n(1, "{}"), "out of bounds");
  // >= 2^63: negative if read as int64.
  expect_rejected(test::safetensors_bytes_n(~uint64_t(0), "{}"), "out of bounds");
  expect_rejected(test::safetensors_bytes_n(uint64_t(1) << 63, "{}"), "out of bounds");
  expect_rejected(test::safetensors_bytes_n(100000001, "{}"), "out of bounds");
  expect_rejected(test::safetensors_bytes_n(3, "{}"), "out of bounds");  // past EOF
}

// A header length over the 100 MB cap is refused even when the file is that large (a
// sparse file: no disk space is used, and no page of it is read).
TEST(SafetensorsHostile, HeaderCapInsideTheFile) {
  test::TempDir tmp("cap");
  const std::string path = tmp / "big.safetensors";
  test::write_bytes(path, test::safetensors_bytes_n(kMaxSafetensorsHeader + 1, "{}"));
  std::filesystem::resize_file(path, kMaxSafetensorsHeader + 64);
  try {
    SafetensorsFile::open(path);
    ADD_FAILURE() << "accepted a header over the cap";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("header length 100000001 is out of bounds"),
              std::string::npos) << e.what();
  }
}

TEST(SafetensorsHostile, HeaderText) {
  expect_rejected(test::safetensors_bytes("{\"a\":"), "invalid JSON");    // truncated
  expect_rejected(test::safetensors_bytes("[1,2,3]  "), "start with '{'");
  expect_rejected(test::safetensors_bytes(" {}"), "start with '{'");
  expect_rejected(test::safetensors_bytes("{} {}"), "invalid JSON");
  expect_rejected(test::safetensors_bytes("{\"\xff\":1}"), "UTF-8");
  expect_rejected(test::safetensors_bytes("{\"\xc0\xaf\":1}"), "UTF-8");   // overlong '/'
  expect_rejected(test::safetensors_bytes("{\"\xed\xa0\x80\":1}"), "UTF-8");  // surrogate
  std::string deep = "{\"a\":" + std::string(200, '[') + std::string(200, ']') + "}";
  expect_rejected(test::safetensors_bytes(deep), "nesting");
  std::string dup = "{\"a\":" + entry("U8", "[1]", "[0,1]") + ",\"a\":" +
                    entry("U8", "[1]", "[1,2]") + "}";
  expect_rejected(test::safetensors_bytes(dup, "xy"), "duplicate key");
}

TEST(SafetensorsHostile, EntryFields) {
  auto one = [](const std::string& e, const std::string& data = "xxxx") {
    return test::safetensors_bytes("{\"w\":" + e + "}", data);
  };
  std::string msg = expect_rejected(one(entry("F33", "[1]", "[0,4]")), "unsupported dtype");
  EXPECT_NE(msg.find("tensor \"w\""), std::string::npos) << msg;
  expect_rejected(one("[1,2]"), "must be an object");
  expect_rejected(one("{\"dtype\":\"F32\",\"shape\":[1]}"), "missing \"data_offsets\"");
  expect_rejected(one("{\"shape\":[1],\"data_offsets\":[0,4]}"), "missing \"dtype\"");
  expect_rejected(one("{\"dtype\":\"F32\",\"data_offsets\":[0,4]}"), "missing \"shape\"");
  expect_rejected(one("{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,4],\"x\":1}"),
                  "unexpected key \"x\"");
  expect_rejected(one("{\"dtype\":32,\"shape\":[1],\"data_offsets\":[0,4]}"), "\"dtype\" must be a string");
  expect_rejected(one(entry("F32", "{}", "[0,4]")), "\"shape\" must be an array");
  expect_rejected(one(entry("F32", "[-1]", "[0,4]")), "non-negative integers");
  expect_rejected(one(entry("F32", "[1.5]", "[0,4]")), "non-negative integers");
  expect_rejected(one(entry("F32", "[\"1\"]", "[0,4]")), "non-negative integers");
  expect_rejected(one(entry("F32", "[1]", "[0]")), "[begin, end]");
  expect_rejected(one(entry("F32", "[1]", "[0,4,8]")), "[begin, end]");
  expect_rejected(one(entry("F32", "[1]", "[-4,0]")), "non-negative integers");
  expect_rejected(one(entry("F32", "[1]", "[0,4.0]")), "non-negative integers");
  expect_rejected(one(entry("F32", "[1]", "[4,0]")), "begin 4 > end 0");
  // Beyond int64 in the JSON itself.
  expect_rejected(one(entry("F32", "[1]", "[0,18446744073709551616]")), "out of 64-bit range");
}

TEST(SafetensorsHostile, ShapeAndSpans) {
  auto one = [](const std::string& e, const std::string& data) {
    return test::safetensors_bytes("{\"w\":" + e + "}", data);
  };
  expect_rejected(one(entry("F32", "[2]", "[0,4]"), "xxxx"), "need 8 bytes but data_offsets span 4");
  expect_rejected(one(entry("F32", "[1]", "[0,8]"), k8), "need 4 bytes");
  // 2^32 x 2^32 elements: the product overflows 64 bits.
  expect_rejected(one(entry("U8", "[4294967296,4294967296]", "[0,0]"), ""), "too large");
  // 2^62 x 4 bytes wraps to 0 in 64-bit arithmetic.
  expect_rejected(one(entry("F32", "[4611686018427387904]", "[0,0]"), ""), "too large");
  // A prefix past int64 followed by a zero dimension must not slip through.
  expect_rejected(one(entry("U8", "[4611686018427387904,2,0]", "[0,0]"), ""), "too large");
  expect_rejected(one(entry("U8", "[4]", "[0,4]"), "xx"), "past the data buffer");
  expect_rejected(one(entry("U8", "[4]", "[1000000,1000004]"), "xxxx"), "past the data buffer");
  expect_rejected(one(entry("U8", "[2]", "[2,4]"), "xxxx"), "gap of 2 bytes");
  expect_rejected(one(entry("U8", "[2]", "[0,2]"), "xxxx"), "2 bytes after the last tensor");
  std::string two = "{\"a\":" + entry("U8", "[4]", "[0,4]") + ",\"b\":" +
                    entry("U8", "[4]", "[2,6]") + "}";
  std::string msg = expect_rejected(test::safetensors_bytes(two, "xxxxxx"), "overlaps tensor \"a\"");
  EXPECT_NE(msg.find("tensor \"b\""), std::string::npos) << msg;
  std::string same = "{\"a\":" + entry("U8", "[4]", "[0,4]") + ",\"b\":" +
                     entry("U8", "[4]", "[0,4]") + "}";
  expect_rejected(test::safetensors_bytes(same, "xxxx"), "overlaps");
  // An empty tensor sitting inside another one's bytes.
  std::string inside = "{\"a\":" + entry("U8", "[4]", "[0,4]") + ",\"b\":" +
                       entry("U8", "[0]", "[2,2]") + "}";
  expect_rejected(test::safetensors_bytes(inside, "xxxx"), "overlaps");
}

TEST(SafetensorsHostile, Metadata) {
  expect_rejected(test::safetensors_bytes("{\"__metadata__\":{\"format\":1}}"),
                  "values must be strings");
  expect_rejected(test::safetensors_bytes("{\"__metadata__\":{\"a\":{\"b\":\"c\"}}}"),
                  "values must be strings");
  expect_rejected(test::safetensors_bytes("{\"__metadata__\":[\"pt\"]}"), "object of strings");
  expect_rejected(test::safetensors_bytes("{\"__metadata__\":null}"), "object of strings");
}

// The accepting side of the same rules: trailing-space padding, tensors stored out of
// name order, empty tensors at a tensor boundary, unicode names.
TEST(SafetensorsHostile, AcceptsWhatTheFormatAllows) {
  std::string h = "{\"b\":" + entry("U8", "[2]", "[0,2]") + ",\"a\":" + entry("U8", "[3]", "[2,5]") +
                  ",\"e\":" + entry("F32", "[0,3]", "[2,2]") + ",\"\xc3\xa9\\u00e9\":" +
                  entry("I16", "[]", "[5,7]") + ",\"__metadata__\":{\"format\":\"pt\"}}   ";
  test::TempDir tmp("ok");
  test::write_bytes(tmp / "ok.safetensors", test::safetensors_bytes(h, "0123456"));
  auto f = SafetensorsFile::open(tmp / "ok.safetensors");
  ASSERT_EQ(f->tensors().size(), 4u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(f->get("a").data), 3), "234");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(f->get("b").data), 2), "01");
  EXPECT_EQ(f->get("e").nbytes, 0u);
  EXPECT_EQ(f->get("\xc3\xa9\xc3\xa9").shape.size(), 0u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(f->get("\xc3\xa9\xc3\xa9").data), 2), "56");
}

TEST(SafetensorsHostile, NotAFile) {
  test::TempDir tmp("nf");
  try {
    SafetensorsFile::open(tmp / "nope.safetensors");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_EQ(e.file_path(), tmp / "nope.safetensors");
  }
  EXPECT_THROW(SafetensorsFile::open(tmp.path()), Error);  // a directory
}

}  // namespace
}  // namespace mg
