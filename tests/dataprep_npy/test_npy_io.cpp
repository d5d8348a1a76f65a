// The .npy writer (format 1.0, 64-byte aligned data, atomic) and the reader's handling of
// other versions, integer dtypes and malformed files (each error names file and field).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// A file with `major`.0 framing around `dict` (padded to 64 bytes) and `data`.
std::string npy_bytes(const std::string& dict, const std::string& data, int major = 1,
                      std::string magic = "\x93NUMPY") {
  const int prefix = major == 1 ? 10 : 12;
  std::string d = dict;
  while ((prefix + d.size() + 1) % 64) d += ' ';
  d += '\n';
  std::string out = magic;
  out += char(major);
  out += char(0);
  for (int k = 0; k < prefix - 8; ++k) out += char((d.size() >> (8 * k)) & 0xff);
  return out + d + data;
}

std::string floats(std::vector<float> v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * 4);
}

std::string write(const test::TempDir& dir, const std::string& name, const std::string& bytes) {
  std::string p = dir / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// read_npy must throw a BadInput error naming the file and the field.
void expect_rejected(const std::string& path, const std::string& field) {
  try {
    read_npy(path);
    FAIL() << "accepted " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_EQ(e.file_path(), path);
    EXPECT_EQ(e.field_name(), field) << e.what();
  }
}

TEST(NpyWriter, LayoutAndRoundTrip) {
  test::TempDir dir;
  std::vector<float> v = {1.5f, -2.25f, 3.f, 0.f, 1e-30f, 7.f};
  write_npy_f32(dir / "a.npy", v.data(), {2, 3});
  NpyHeader h = read_npy_header(dir / "a.npy");
  EXPECT_EQ(h.major, 1);
  EXPECT_EQ(h.data_offset % 64, 0);
  EXPECT_EQ(h.dtype, "<f4");
  EXPECT_EQ(h.shape, (std::vector<int64_t>{2, 3}));
  std::vector<int64_t> shape;
  EXPECT_EQ(read_npy_f32(dir / "a.npy", &shape), v);
  EXPECT_EQ(shape, (std::vector<int64_t>{2, 3}));
  std::vector<double> d = {0.1, 1e300};
  write_npy_f64(dir / "b.npy", d.data(), {2});
  EXPECT_EQ(read_npy(dir / "b.npy").data, d);
  std::vector<int64_t> i = {-5, int64_t(1) << 40};
  write_npy_i64(dir / "c.npy", i.data(), {2, 1});
  NpyArray c = read_npy(dir / "c.npy");
  EXPECT_EQ(c.dtype, "<i8");
  EXPECT_EQ(c.data, (std::vector<double>{-5.0, double(int64_t(1) << 40)}));
  write_npy_f32(dir / "empty.npy", nullptr, {0, 263});
  EXPECT_EQ(read_npy(dir / "empty.npy").size(), 0);
  EXPECT_TRUE(test::partial_leftovers(dir / "a.npy").empty());
}

TEST(NpyWriter, NumpyReadsWhatWeWrite) {
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir;
  std::vector<float> v(4 * 263);
  for (size_t k = 0; k < v.size(); ++k) v[k] = float(k) * 0.5f - 3.f;
  write_npy_f32(dir / "f.npy", v.data(), {4, 263});
  std::vector<double> d = {1.0 / 3.0, -2.0, 4.5};
  write_npy_f64(dir / "d.npy", d.data(), {3});
  auto r = test::run_python(
      "import numpy as np\n"
      "f = np.load('" + dir / "f.npy" + "')\n"
      "assert f.dtype == np.float32 and f.shape == (4, 263), (f.dtype, f.shape)\n"
      "assert (f.ravel() == np.arange(4 * 263, dtype=np.float32) * 0.5 - 3).all()\n"
      "d = np.load('" + dir / "d.npy" + "')\n"
      "assert d.dtype == np.float64 and d.shape == (3,) and d[0] == 1 / 3 and d[2] == 4.5\n"
      "print('ok')\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos);
}

TEST(NpyWriter, FailedWriteLeavesNothing) {
  // The target is a non-empty directory: the final rename fails, nothing is left behind.
  test::TempDir dir;
  std::filesystem::create_directories(dir / "x.npy/inside");
  float v = 1;
  EXPECT_THROW(write_npy_f32(dir / "x.npy", &v, {1}), Error);
  EXPECT_TRUE(test::partial_leftovers(dir / "x.npy").empty());
  EXPECT_TRUE(std::filesystem::is_directory(dir / "x.npy/inside"));
}

TEST(NpyReader, Versions2And3AndIntegerDtypes) {
  test::TempDir dir;
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }";
  for (int major : {2, 3}) {
    auto p = write(dir, "v" + std::to_string(major) + ".npy", npy_bytes(dict, floats({4.f, 5.f}), major));
    EXPECT_EQ(read_npy(p).data, (std::vector<double>{4.0, 5.0}));
    EXPECT_EQ(read_npy_header(p).major, major);
  }
  int32_t i4[2] = {-7, 9};
  int16_t i2[3] = {-3, 0, 300};
  auto p4 = write(dir, "i4.npy", npy_bytes("{'descr': '<i4', 'fortran_order': False, 'shape': (1, 2), }",
                                          std::string(reinterpret_cast<char*>(i4), 8)));
  auto p2 = write(dir, "i2.npy", npy_bytes("{\"descr\": \"<i2\", \"shape\": (3,), \"fortran_order\": False}",
                                          std::string(reinterpret_cast<char*>(i2), 6)));
  EXPECT_EQ(read_npy(p4).data, (std::vector<double>{-7, 9}));
  EXPECT_EQ(read_npy(p2).data, (std::vector<double>{-3, 0, 300}));
  auto scalar = write(dir, "s.npy", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (), }", floats({2.f})));
  EXPECT_EQ(read_npy(scalar).data, (std::vector<double>{2.0}));
}

TEST(NpyReader, MalformedFilesNameTheField) {
  test::TempDir dir;
  const std::string ok = "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }";
  const std::string data = floats({1.f, 2.f});
  expect_rejected(write(dir, "magic.npy", npy_bytes(ok, data, 1, "\x93NUMPZ")), "magic");
  expect_rejected(write(dir, "tiny.npy", "\x93NUM"), "magic");
  expect_rejected(write(dir, "version.npy", npy_bytes(ok, data, 4)), "version");
  std::string full = npy_bytes(ok, data);
  expect_rejected(write(dir, "cut_header.npy", full.substr(0, 40)), "header_len");
  std::string absurd = full;
  absurd[8] = char(0xff), absurd[9] = char(0xff);
  expect_rejected(write(dir, "absurd.npy", absurd), "header_len");
  expect_rejected(write(dir, "garbled.npy", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2,", data)), "shape");
  expect_rejected(write(dir, "nodict.npy", npy_bytes("descr <f4", data)), "header");
  expect_rejected(write(dir, "missing.npy", npy_bytes("{'descr': '<f4', 'shape': (2,), }", data)), "fortran_order");
  expect_rejected(write(dir, "big.npy", npy_bytes("{'descr': '>f4', 'fortran_order': False, 'shape': (2,), }", data)), "descr");
  expect_rejected(write(dir, "fortran.npy", npy_bytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2,), }", data)), "fortran_order");
  expect_rejected(write(dir, "dtype.npy", npy_bytes("{'descr': '<c8', 'fortran_order': False, 'shape': (2,), }", data)), "descr");
  expect_rejected(write(dir, "u1.npy", npy_bytes("{'descr': '|u1', 'fortran_order': False, 'shape': (2,), }", data)), "descr");
  expect_rejected(write(dir, "short.npy", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }", data)), "data");
  expect_rejected(write(dir, "negshape.npy", npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (-2,), }", data)), "shape");
  EXPECT_THROW(read_npy(dir / "does_not_exist.npy"), Error);
}

}  // namespace
}  // namespace mg
