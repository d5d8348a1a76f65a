// Writer -> reader round trips, and the byte layout the writer produces.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

std::vector<uint8_t> pattern(size_t n, uint8_t seed) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = uint8_t(i * 131 + seed);
  return v;
}

TEST(SafetensorsDType, NamesAndSizes) {
  EXPECT_STREQ(dtype_name(DType::BF16), "BF16");
  EXPECT_EQ(dtype_size(DType::BOOL), 1u);
  EXPECT_EQ(dtype_size(DType::F16), 2u);
  EXPECT_EQ(dtype_size(DType::BF16), 2u);
  EXPECT_EQ(dtype_size(DType::I32), 4u);
  EXPECT_EQ(dtype_size(DType::F32), 4u);
  EXPECT_EQ(dtype_size(DType::I64), 8u);
  EXPECT_EQ(dtype_size(DType::F64), 8u);
  for (const char* n : {"BOOL", "U8", "I8", "I16", "U16", "F16", "BF16", "I32", "U32", "F32",
                        "F64", "I64", "U64"})
    EXPECT_STREQ(dtype_name(parse_dtype(n)), n);
  EXPECT_THROW(parse_dtype("F8_E4M3"), Error);
  EXPECT_THROW(parse_dtype("f32"), Error);
}

TEST(SafetensorsRoundTrip, EveryDTypeBytesEqual) {
  test::TempDir tmp("st");
  const std::vector<DType> types = {DType::BOOL, DType::U8,  DType::I8,  DType::I16, DType::U16,
                                    DType::F16,  DType::BF16, DType::I32, DType::U32, DType::F32,
                                    DType::F64,  DType::I64, DType::U64};
  std::vector<std::vector<uint8_t>> data;
  SafetensorsWriter w;
  for (size_t i = 0; i < types.size(); ++i) {
    std::vector<int64_t> shape = {int64_t(i % 3 + 1), 5};
    data.push_back(pattern(size_t(shape[0] * 5) * dtype_size(types[i]), uint8_t(i)));
    w.add(std::string("t.") + dtype_name(types[i]), types[i], shape, data.back().data(),
          data.back().size());
  }
  w.set_metadata("note", "round trip");
  const std::string path = tmp / "rt.safetensors";
  w.write(path);
  EXPECT_FALSE(std::filesystem::exists(partial_path(path)));

  auto f = SafetensorsFile::open(path);
  ASSERT_EQ(f->tensors().size(), types.size());
  for (size_t i = 0; i < types.size(); ++i) {
    const TensorView& t = f->get(std::string("t.") + dtype_name(types[i]));
    EXPECT_EQ(t.dtype, types[i]);
    EXPECT_EQ(t.shape, (std::vector<int64_t>{int64_t(i % 3 + 1), 5}));
    EXPECT_EQ(t.numel(), int64_t(i % 3 + 1) * 5);
    ASSERT_EQ(t.nbytes, data[i].size());
    EXPECT_EQ(std::memcmp(t.data, data[i].data(), t.nbytes), 0) << t.name;
  }
  EXPECT_EQ(f->metadata().at("format"), "pt");
  EXPECT_EQ(f->metadata().at("note"), "round trip");
  EXPECT_EQ(f->find("absent"), nullptr);
  try {
    f->get("absent");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("missing tensor absent"), std::string::npos);
    EXPECT_EQ(e.file_path(), path);
  }
}

// Scalars (shape []), empty tensors and a file without tensors are all legal.
TEST(SafetensorsRoundTrip, ScalarEmptyAndNoTensors) {
  test::TempDir tmp("st");
  float scalar = 2.5f;
  SafetensorsWriter w;
  w.add("scalar", DType::F32, {}, &scalar, 4);
  w.add("empty", DType::F16, {0, 7}, nullptr, 0);
  w.write(tmp / "a.safetensors");
  auto f = SafetensorsFile::open(tmp / "a.safetensors");
  EXPECT_EQ(f->get("scalar").numel(), 1);
  EXPECT_TRUE(f->get("scalar").shape.empty());
  float back;
  std::memcpy(&back, f->get("scalar").data, 4);
  EXPECT_EQ(back, 2.5f);
  EXPECT_EQ(f->get("empty").numel(), 0);
  EXPECT_EQ(f->get("empty").nbytes, 0u);

  SafetensorsWriter none;
  none.write(tmp / "none.safetensors");
  auto g = SafetensorsFile::open(tmp / "none.safetensors");
  EXPECT_TRUE(g->tensors().empty());
  EXPECT_EQ(g->metadata().at("format"), "pt");
}

// Layout: length field = header size, header a multiple of 8 padded with spaces, data
// in insertion order right after it, format "pt" in the metadata.
TEST(SafetensorsRoundTrip, WriterLayout) {
  test::TempDir tmp("st");
  std::vector<uint8_t> a = pattern(12, 1), b = pattern(6, 2);
  SafetensorsWriter w;
  w.add("zz_first", DType::I32, {3}, a.data(), a.size());
  w.add("aa_second", DType::BF16, {3}, b.data(), b.size());
  w.write(tmp / "l.safetensors");
  std::string bytes = read_file(tmp / "l.safetensors");
  uint64_t n = 0;
  for (int i = 7; i >= 0; --i) n = (n << 8) | uint8_t(bytes[i]);
  EXPECT_EQ(n % 8, 0u);
  ASSERT_EQ(bytes.size(), 8 + n + 18);
  std::string header = bytes.substr(8, n);
  EXPECT_EQ(header[0], '{');
  size_t last = header.find_last_not_of(' ');
  EXPECT_EQ(header[last], '}');
  EXPECT_LT(n - 1 - last, 8u);  // padding only to the next multiple of 8
  Json j = Json::parse(header);
  EXPECT_EQ(j.at("__metadata__").at("format").as_string(), "pt");
  EXPECT_EQ(j.at("zz_first").at("data_offsets").as_array()[0].as_int(), 0);
  EXPECT_EQ(j.at("aa_second").at("data_offsets").as_array()[0].as_int(), 12);
  EXPECT_EQ(bytes.substr(8 + n, 12), std::string(a.begin(), a.end()));
  EXPECT_EQ(bytes.substr(8 + n + 12), std::string(b.begin(), b.end()));
}

TEST(SafetensorsWriter, RejectsCallerMistakes) {
  float x[4] = {};
  SafetensorsWriter w;
  EXPECT_THROW(w.add("x", DType::F32, {2, 2}, x, 15), Error);   // wrong byte count
  EXPECT_THROW(w.add("x", DType::F32, {-1}, x, 4), Error);      // negative dim
  EXPECT_THROW(w.add("__metadata__", DType::F32, {1}, x, 4), Error);
  w.add("x", DType::F32, {4}, x, 16);
  EXPECT_THROW(w.add("x", DType::F32, {4}, x, 16), Error);      // duplicate
  EXPECT_THROW(w.set_metadata("format", "np"), Error);
  w.set_metadata("format", "pt");
}

}  // namespace
}  // namespace mg
