// H5File: round trips of every element type, strings and attributes; the checks on read
// (shape, type class, narrowing) and that failures are mg::Errors naming file + dataset
// with nothing printed by HDF5 itself.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "dataprep/h5/h5io.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

TEST(H5io, NumericRoundTripEveryType) {
  test::TempDir dir("h5io");
  const std::string path = dir / "a.h5";
  {
    H5File w = H5File::create(path);
    w.write("/f32", std::vector<float>{1.5f, -2.25f, 3e-8f, 6.0f}, {2, 2});
    w.write("/f64", std::vector<double>{0.1, 1e300});
    w.write("/i16", std::vector<int16_t>{-32768, 32767});
    w.write("/i32", std::vector<int32_t>{-7, 0, 2147483647});
    w.write("/g/deep/i64", std::vector<int64_t>{int64_t(1) << 40, -1});
    w.write("/u8", std::vector<uint8_t>{0, 255});
    w.write("/empty", std::vector<float>{}, {0, 263});
    w.close();
  }
  H5File r = H5File::open(path);
  std::vector<int64_t> shape;
  EXPECT_EQ(r.read<float>("/f32", &shape), (std::vector<float>{1.5f, -2.25f, 3e-8f, 6.0f}));
  EXPECT_EQ(shape, (std::vector<int64_t>{2, 2}));
  EXPECT_EQ(r.read_1d<double>("/f64", 2), (std::vector<double>{0.1, 1e300}));
  EXPECT_EQ(r.read_1d<int16_t>("/i16"), (std::vector<int16_t>{-32768, 32767}));
  EXPECT_EQ(r.read_1d<int32_t>("/i32", 3), (std::vector<int32_t>{-7, 0, 2147483647}));
  EXPECT_EQ(r.read_1d<int64_t>("/g/deep/i64"), (std::vector<int64_t>{int64_t(1) << 40, -1}));
  EXPECT_EQ(r.read_1d<uint8_t>("/u8"), (std::vector<uint8_t>{0, 255}));
  // Widening integer reads are allowed (int16 stored, int64 wanted).
  EXPECT_EQ(r.read_1d<int64_t>("/i16"), (std::vector<int64_t>{-32768, 32767}));
  int64_t rows = -1;
  EXPECT_TRUE(r.read_2d<float>("/empty", 0, 263, &rows).empty());
  EXPECT_EQ(rows, 0);
  EXPECT_TRUE(r.exists("/g/deep/i64"));
  EXPECT_FALSE(r.exists("/g/nope/i64"));
  EXPECT_EQ(r.list("/"), (std::vector<std::string>{"empty", "f32", "f64", "g", "i16", "i32", "u8"}));
}

TEST(H5io, StringsAndAttributes) {
  test::TempDir dir("h5io");
  const std::string path = dir / "s.h5";
  const std::vector<std::string> words{"a person walks.", "", "überquert — 歩く", std::string(5000, 'x')};
  {
    H5File w = H5File::create(path);
    w.write_strings("/captions/text", words);
    w.write_strings("/none", {});
    w.set_attr("/", "format", "motiongpt.test");
    w.set_attr("/", "version", 3);
    w.set_attr("/", "fps", 12.5);
    w.set_attr("/captions/text", "note", std::string("per-dataset"));
    w.set_attr("/", "version", 4);  // replaced, not duplicated
    w.close();
  }
  H5File r = H5File::open(path);
  EXPECT_EQ(r.read_strings("/captions/text", 4), words);
  EXPECT_TRUE(r.read_strings("/none").empty());
  EXPECT_EQ(r.attr_string("/", "format"), "motiongpt.test");
  EXPECT_EQ(r.attr_int("/", "version"), 4);
  EXPECT_DOUBLE_EQ(r.attr_double("/", "fps"), 12.5);
  EXPECT_DOUBLE_EQ(r.attr_double("/", "version"), 4.0);  // integers read as double too
  EXPECT_EQ(r.attr_string("/captions/text", "note"), "per-dataset");
  EXPECT_TRUE(r.has_attr("/", "fps"));
  EXPECT_FALSE(r.has_attr("/", "missing"));
  EXPECT_FALSE(r.has_attr("/nope", "fps"));
}

TEST(H5io, ReadRowsIsAHyperslab) {
  test::TempDir dir("h5io");
  std::vector<float> v(10 * 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i);
  {
    H5File w = H5File::create(dir / "r.h5");
    w.write("/x", v, {10, 3}, H5WriteOptions{4, 4});  // chunked (threshold 4) and gzip
    w.close();
  }
  H5File r = H5File::open(dir / "r.h5");
  EXPECT_EQ(r.read_rows<float>("/x", 7, 2), (std::vector<float>{21, 22, 23, 24, 25, 26}));
  EXPECT_TRUE(r.read_rows<float>("/x", 10, 0).empty());
  EXPECT_THROW(r.read_rows<float>("/x", 9, 2), Error);
  EXPECT_EQ(r.read<float>("/x"), v);
}

// The error text for a row-count mismatch names the file, the dataset and the rule.
TEST(H5io, ShapeErrorsNameFileDatasetAndExpectation) {
  test::TempDir dir("h5io");
  {
    H5File w = H5File::create(dir / "tmp.partial", "motions.h5");
    w.write("/offsets", std::vector<int64_t>(12, 0));
    w.write("/m", std::vector<float>(6, 0.f), {2, 3});
    w.close();
  }
  H5File r = H5File::open(dir / "tmp.partial", "motions.h5");
  try {
    r.read_1d<int64_t>("/offsets", 13, "ids+1");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "motions.h5: /offsets: has 12 rows, expected ids+1 = 13");
    EXPECT_EQ(e.exit_code(), 2);
  }
  EXPECT_THROW(r.read_1d<float>("/m"), Error);                 // 2-D read as 1-D
  EXPECT_THROW(r.read_2d<float>("/m", -1, 4), Error);          // 3 columns, not 4
  EXPECT_THROW(r.read_2d<float>("/offsets", -1, -1), Error);   // 1-D read as 2-D
  EXPECT_NO_THROW(r.read_2d<float>("/m", 2, 3));
}

TEST(H5io, TypeClassAndNarrowingAreRejected) {
  test::TempDir dir("h5io");
  {
    H5File w = H5File::create(dir / "t.h5");
    w.write("/i64", std::vector<int64_t>{1, 2});
    w.write("/f", std::vector<float>{1.f});
    w.write_strings("/s", {"x"});
    w.close();
  }
  H5File r = H5File::open(dir / "t.h5");
  EXPECT_THROW(r.read_1d<float>("/i64"), Error);    // integer read as float
  EXPECT_THROW(r.read_1d<int32_t>("/f"), Error);    // float read as integer
  EXPECT_THROW(r.read_1d<int32_t>("/i64"), Error);  // narrowing 64 -> 32 bits
  EXPECT_THROW(r.read_strings("/f"), Error);
  EXPECT_THROW(r.read_1d<int32_t>("/s"), Error);
  EXPECT_THROW(r.attr_int("/", "version"), Error);  // missing attribute
}

TEST(H5io, FailuresAreErrorsAndHdf5PrintsNothing) {
  test::TempDir dir("h5io");
  { std::ofstream(dir / "garbage.h5") << "this is not an HDF5 file\n"; }
  testing::internal::CaptureStderr();
  std::string msg;
  try {
    H5File::open(dir / "garbage.h5");
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_THROW(H5File::open(dir / "missing.h5"), Error);
  EXPECT_THROW(H5File::create(dir / "no/such/dir/x.h5"), Error);
  {
    H5File w = H5File::create(dir / "ok.h5");
    w.close();
    H5File r = H5File::open(dir / "ok.h5");
    try {
      r.read_1d<float>("/features");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("ok.h5: /features: missing dataset"), std::string::npos) << e.what();
    }
  }
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(msg.find("garbage.h5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not a readable HDF5 file"), std::string::npos) << msg;
  EXPECT_EQ(err.find("HDF5-DIAG"), std::string::npos) << err;
}

}  // namespace
}  // namespace mg

namespace mg {
namespace {

// Large datasets are chunked along rows and compressed when asked (h5py as the reader).
TEST(H5io, ChunkingAndGzipAsH5pySeesThem) {
  MG_REQUIRE_PYTHON("numpy,h5py");
  test::TempDir dir("h5io");
  const std::string path = dir / "c.h5";
  {
    H5File w = H5File::create(path);
    w.write("/big", std::vector<float>(100000 * 3, 1.f), {100000, 3});  // above the threshold
    w.write("/small", std::vector<float>(30, 2.f), {10, 3});
    w.write("/zipped", std::vector<int32_t>(1000, 7), {}, H5WriteOptions{1 << 16, 4});
    w.close();
  }
  test::CommandResult py = test::run_python(R"(
import h5py
f = h5py.File(')" + path + R"(', 'r')
assert f['big'].chunks == (87381, 3), f['big'].chunks   # 1 MiB / 12-byte rows
assert f['big'].compression is None
assert f['small'].chunks is None
assert f['zipped'].chunks == (1000,) and f['zipped'].compression == 'gzip'
assert f['zipped'].shuffle and (f['zipped'][:] == 7).all()
)");
  EXPECT_EQ(py.exit_code, 0) << py.output;
}

}  // namespace
}  // namespace mg
