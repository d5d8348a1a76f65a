// Interoperability against an independent writer/reader: python3 assembles and parses
// safetensors files by hand from the format description (struct + json, the byte
// layout of docs/formats.md#safetensors), so neither side shares code with ours.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "checkpoints/safetensors/safetensors.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// The values both sides agree on, element i of each tensor:
//   f32: i*0.5-3   f16: i*0.25-1   bf16: i*2-7   i64: (i-2)*10^12   i32: 7-3i
constexpr int kN = 6;
double f32_value(int i) { return i * 0.5 - 3; }
double f16_value(int i) { return i * 0.25 - 1; }
double bf16_value(int i) { return i * 2.0 - 7; }
int64_t i64_value(int i) { return (int64_t(i) - 2) * 1000000000000LL; }
int32_t i32_value(int i) { return 7 - 3 * i; }

const char* kPyValues = R"(
N = 6
vals = {
  "f32": ("<f", "F32", [i * 0.5 - 3 for i in range(N)]),
  "f16": ("<e", "F16", [i * 0.25 - 1 for i in range(N)]),
  "i64": ("<q", "I64", [(i - 2) * 10**12 for i in range(N)]),
  "i32": ("<i", "I32", [7 - 3 * i for i in range(N)]),
}
def bf16_bytes(xs):  # bf16 = the high half of the float32 pattern (values are exact)
  return b"".join(struct.pack("<f", x)[2:4] for x in xs)
bf16 = [i * 2.0 - 7 for i in range(N)]
)";

float half_to_float(uint16_t h) {
  int exp = (h >> 10) & 0x1F, mant = h & 0x3FF;
  double v = exp == 0 ? std::ldexp(mant, -24) : std::ldexp(1024 + mant, exp - 25);
  return float((h & 0x8000) ? -v : v);
}

template <typename T>
T element(const TensorView& t, int i) {
  T v;
  std::memcpy(&v, t.data + size_t(i) * sizeof(T), sizeof(T));
  return v;
}

TEST(SafetensorsOracle, ReadsFileWrittenByPython) {
  MG_REQUIRE_PYTHON("struct,json");
  test::TempDir tmp("py");
  const std::string path = tmp / "py.safetensors";
  std::string code = std::string("import json, struct\n") + kPyValues + R"(
header, blobs, off = {}, [], 0
for name, (fmt, code, xs) in vals.items():
  b = b"".join(struct.pack(fmt, x) for x in xs)
  header[name] = {"dtype": code, "shape": [2, 3], "data_offsets": [off, off + len(b)]}
  blobs.append(b); off += len(b)
b = bf16_bytes(bf16)
header["bf16"] = {"dtype": "BF16", "shape": [3, 2], "data_offsets": [off, off + len(b)]}
blobs.append(b)
header["__metadata__"] = {"format": "pt", "source": "oracle"}
h = json.dumps(header).encode()  # unpadded: readers must not need padding
open(")" + path + R"(", "wb").write(struct.pack("<Q", len(h)) + h + b"".join(blobs))
)";
  auto r = test::run_python(code);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  auto f = SafetensorsFile::open(path);
  EXPECT_EQ(f->metadata().at("source"), "oracle");
  const TensorView& bf = f->get("bf16");
  EXPECT_EQ(bf.shape, (std::vector<int64_t>{3, 2}));
  for (int i = 0; i < kN; ++i) {
    EXPECT_EQ(element<float>(f->get("f32"), i), float(f32_value(i)));
    EXPECT_EQ(half_to_float(element<uint16_t>(f->get("f16"), i)), float(f16_value(i)));
    uint32_t bits = uint32_t(element<uint16_t>(bf, i)) << 16;
    float v;
    std::memcpy(&v, &bits, 4);
    EXPECT_EQ(v, float(bf16_value(i)));
    EXPECT_EQ(element<int64_t>(f->get("i64"), i), i64_value(i));
    EXPECT_EQ(element<int32_t>(f->get("i32"), i), i32_value(i));
  }
  EXPECT_EQ(f->get("f16").dtype, DType::F16);
  EXPECT_EQ(f->get("i64").dtype, DType::I64);
}

TEST(SafetensorsOracle, PythonReadsOurFile) {
  MG_REQUIRE_PYTHON("struct,json");
  test::TempDir tmp("py");
  const std::string path = tmp / "ours.safetensors";
  std::vector<float> f32(kN);
  std::vector<int64_t> i64(kN);
  std::vector<int32_t> i32(kN);
  std::vector<uint16_t> bf16(kN);
  for (int i = 0; i < kN; ++i) {
    f32[i] = float(f32_value(i));
    i64[i] = i64_value(i);
    i32[i] = i32_value(i);
    float b = float(bf16_value(i));
    uint32_t bits;
    std::memcpy(&bits, &b, 4);
    bf16[i] = uint16_t(bits >> 16);
  }
  SafetensorsWriter w;
  w.add("i32", DType::I32, {2, 3}, i32.data(), i32.size() * 4);   // 4-byte tensor first:
  w.add("i64", DType::I64, {2, 3}, i64.data(), i64.size() * 8);   // i64 lands at offset 24
  w.add("f32", DType::F32, {kN}, f32.data(), f32.size() * 4);
  w.add("bf16", DType::BF16, {3, 2}, bf16.data(), bf16.size() * 2);
  w.set_metadata("who", "c++");
  w.write(path);
  std::string code = std::string("import json, struct, sys\n") + kPyValues + R"(
raw = open(")" + path + R"(", "rb").read()
n, = struct.unpack("<Q", raw[:8])
assert n % 8 == 0, n
text = raw[8:8 + n].decode("utf-8")
assert text.startswith("{") and text.rstrip(" ").endswith("}"), text
h = json.loads(text)
assert h.pop("__metadata__") == {"format": "pt", "who": "c++"}
data = raw[8 + n:]
spans = sorted(tuple(e["data_offsets"]) for e in h.values())
pos = 0
for b, e in spans:
  assert b == pos, spans; pos = e
assert pos == len(data), (pos, len(data))
def get(name, fmt):
  e = h[name]; b, end = e["data_offsets"]
  k = struct.calcsize(fmt)
  return e["shape"], e["dtype"], [struct.unpack(fmt, data[i:i + k])[0] for i in range(b, end, k)]
assert get("f32", "<f") == ([6], "F32", vals["f32"][2])
assert get("i64", "<q") == ([2, 3], "I64", vals["i64"][2])
assert get("i32", "<i") == ([2, 3], "I32", vals["i32"][2])
e = h["bf16"]; b, end = e["data_offsets"]
assert e["dtype"] == "BF16" and e["shape"] == [3, 2]
assert data[b:end] == bf16_bytes(bf16)
print("oracle ok")
)";
  auto r = test::run_python(code);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("oracle ok"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mg
