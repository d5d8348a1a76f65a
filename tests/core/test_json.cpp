// core/json: what the writer promises (shortest round-trip numbers, no NaN/Infinity,
// UTF-8 only, escaped control characters), what the parser refuses, and a round trip
// through Python's json module on tricky values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// The message of the mg::Error that `f` throws ("" when it throws none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

uint64_t bits_of(double d) {
  uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

TEST(JsonWrite, NumbersInTheirShortestRoundTripForm) {
  EXPECT_EQ(Json(0.05).dump(), "0.05");
  EXPECT_EQ(Json(0.1).dump(), "0.1");
  EXPECT_EQ(Json(5.0e-4).dump(), "0.0005");
  EXPECT_EQ(Json(1.0 / 3).dump(), "0.3333333333333333");
  EXPECT_EQ(Json(1e300).dump(), "1e+300");
  EXPECT_EQ(Json(5e-324).dump(), "5e-324");
  // A double keeps a '.' or an exponent, so it reads back as a double.
  EXPECT_EQ(Json(1.0).dump(), "1.0");
  EXPECT_EQ(Json(-0.0).dump(), "-0.0");
  EXPECT_EQ(Json(250.0).dump(), "250.0");
  // Integers stay integers, exactly.
  EXPECT_EQ(Json(3).dump(), "3");
  EXPECT_EQ(Json(int64_t(9007199254740993)).dump(), "9007199254740993");
  EXPECT_EQ(Json(std::numeric_limits<int64_t>::min()).dump(), "-9223372036854775808");
  EXPECT_EQ(Json(uint64_t(18446744073709551615u)).dump(), "1.8446744073709552e+19");
}

TEST(JsonWrite, EveryDoubleParsesBackBitForBit) {
  std::mt19937_64 rng(7);
  std::vector<double> values = {0.0, -0.0, 0.05, 1e-310, 2.2250738585072014e-308,
                                1.7976931348623157e308, -123456.789, 1e16, 1e21};
  for (int i = 0; i < 2000; ++i) {
    uint64_t b = rng();
    double d;
    std::memcpy(&d, &b, sizeof d);
    if (std::isfinite(d)) values.push_back(d);
  }
  for (double d : values) {
    const std::string text = Json(d).dump();
    const Json back = Json::parse(text);
    ASSERT_FALSE(back.is_integer()) << text;
    EXPECT_EQ(bits_of(back.as_double()), bits_of(d)) << text;
  }
}

TEST(JsonWrite, NonFiniteNumbersAreRefusedNamingTheKey) {
  Json doc = Json::object();
  doc["steps"].push_back(Json::object());
  doc["steps"].push_back(Json::object());
  Json bad = Json::object();
  bad["loss"] = std::nan("");
  doc["steps"].push_back(bad);
  const std::string msg = error_of([&] { doc.dump(); });
  EXPECT_NE(msg.find("steps[2].loss"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
  EXPECT_NE(error_of([] { Json(std::numeric_limits<double>::infinity()).dump(); }), "");
  EXPECT_NE(error_of([] { Json(-std::numeric_limits<double>::infinity()).dump(2); }), "");
}

TEST(JsonWrite, NumberOrNullIsNullForNonFinite) {
  EXPECT_TRUE(Json::number_or_null(std::nan("")).is_null());
  EXPECT_TRUE(Json::number_or_null(-std::numeric_limits<double>::infinity()).is_null());
  EXPECT_EQ(Json::number_or_null(0.25).dump(), "0.25");
  Json o = Json::object();
  o["fid"] = Json::number_or_null(std::nan(""));
  EXPECT_EQ(o.dump(), "{\"fid\":null}");
}

TEST(JsonWrite, ControlCharactersAreEscapedAndUtf8KeptAsIs) {
  EXPECT_EQ(Json(std::string("a\"b\\c\n\r\t\b\f\x01\x1f\x7f", 13)).dump(),
            "\"a\\\"b\\\\c\\n\\r\\t\\u0008\\u000c\\u0001\\u001f\x7f\"");
  EXPECT_EQ(Json(std::string("nul\0end", 7)).dump(), "\"nul\\u0000end\"");
  EXPECT_EQ(Json("caf\xc3\xa9 \xf0\x9f\x98\x80").dump(), "\"caf\xc3\xa9 \xf0\x9f\x98\x80\"");
  // What it writes, it reads back.
  const char kTricky[] = "q\"\\/\b\f\n\r\t\x01\x7f\0 \xe2\x80\xa8 \xf4\x8f\xbf\xbf";
  const std::string tricky(kTricky, sizeof kTricky - 1);
  EXPECT_EQ(Json::parse(Json(tricky).dump()).as_string(), tricky);
}

TEST(JsonWrite, InvalidUtf8IsRefusedNamingTheKey) {
  Json doc = Json::object();
  doc["captions"].push_back("fine");
  doc["captions"].push_back("caf\xe9");  // Latin-1, not UTF-8
  const std::string msg = error_of([&] { doc.dump(); });
  EXPECT_NE(msg.find("captions[1]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("UTF-8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("caf\\xE9"), std::string::npos) << msg;  // the message itself is UTF-8
  Json key = Json::object();
  key["\xff"] = 1;
  EXPECT_NE(error_of([&] { key.dump(); }).find("UTF-8"), std::string::npos);
  for (const char* s : {"\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x82"})
    EXPECT_NE(error_of([&] { Json(s).dump(); }), "") << s;
}

TEST(JsonParse, RejectsInvalidUtf8) {
  for (const char* text : {"\"\xff\"", "\"\xc0\xaf\"", "\"\xed\xa0\x80\"", "\"\xe2\x82\"",
                           "\"\xf8\x88\x80\x80\x80\"", "{\"k\xfe\":1}", "[\"ok\", \"\x80\"]"}) {
    const std::string msg = error_of([&] { Json::parse(text, "t.json"); });
    EXPECT_NE(msg.find("UTF-8"), std::string::npos) << text << " -> " << msg;
    EXPECT_NE(msg.find("t.json"), std::string::npos) << msg;
  }
  EXPECT_NE(error_of([] { Json::parse("\xef\xbb\xbf{}"); }), "");  // no BOM
}

TEST(JsonParse, RejectsLoneSurrogates) {
  for (const char* text : {"\"\\ud800\"", "\"\\udc00\"", "\"\\ud800\\u0041\"", "\"\\ud800x\"",
                           "\"\\udbff\\udbff\""})
    EXPECT_NE(error_of([&] { Json::parse(text); }).find("surrogate"), std::string::npos) << text;
  EXPECT_EQ(Json::parse("\"\\ud83d\\ude00\"").as_string(), "\xf0\x9f\x98\x80");
}

TEST(JsonParse, RejectsTrailingGarbage) {
  for (const char* text : {"{} x", "1 2", "[1],", "\"a\"\"b\"", "nullnull"})
    EXPECT_NE(error_of([&] { Json::parse(text); }).find("trailing"), std::string::npos) << text;
  EXPECT_NE(error_of([] { Json::parse(std::string("{}\0", 3)); }).find("trailing"), std::string::npos);
  EXPECT_NO_THROW(Json::parse(" \t\r\n{} \n"));
}

TEST(JsonParse, RejectsDuplicateKeysNamingThem) {
  const std::string msg = error_of([] { Json::parse("{\"a\":1,\"lr\":2,\"lr\":3}", "cfg.json"); });
  EXPECT_NE(msg.find("duplicate key \"lr\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("cfg.json"), std::string::npos) << msg;
  EXPECT_NE(error_of([] { Json::parse("{\"x\":{\"b\":1,\"b\":1}}"); }).find("\"b\""), std::string::npos);
  // The same key in two objects is fine.
  EXPECT_NO_THROW(Json::parse("[{\"a\":1},{\"a\":2}]"));
}

TEST(JsonParse, NumbersAreExactAndRangeChecked) {
  EXPECT_EQ(Json::parse("9223372036854775807").as_int(), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(Json::parse("-9223372036854775808").as_int(), std::numeric_limits<int64_t>::min());
  EXPECT_NE(error_of([] { Json::parse("9223372036854775808"); }).find("64-bit"), std::string::npos);
  EXPECT_NE(error_of([] { Json::parse("1e400"); }).find("out of range"), std::string::npos);
  EXPECT_EQ(Json::parse("0.1").as_double(), 0.1);
  EXPECT_EQ(Json::parse("-2.5E-3").as_double(), -2.5e-3);
  EXPECT_EQ(Json::parse("1e-400").as_double(), 0.0);  // underflow rounds to zero, as Python
  for (const char* text : {"01", "1.", ".5", "+1", "1e", "-", "NaN", "Infinity", "0x10"})
    EXPECT_NE(error_of([&] { Json::parse(text); }), "") << text;
}

// The writer's output read by Python's json module gives the intended values, and what
// Python writes (ensure_ascii on and off) parses back to the same document.
TEST(JsonPython, RoundTripThroughPythonsJsonModule) {
  MG_REQUIRE_PYTHON("json");
  test::TempDir dir("json");
  Json doc = Json::object();
  doc["lr"] = 0.05;
  doc["third"] = 1.0 / 3;
  doc["one"] = 1.0;
  doc["negzero"] = -0.0;
  doc["tiny"] = 5e-324;
  doc["huge"] = 1.7976931348623157e308;
  doc["big"] = int64_t(9007199254740993);
  doc["min"] = std::numeric_limits<int64_t>::min();
  const char kText[] = "q\"\\/\n\t\x01\x7f\0 caf\xc3\xa9 \xe2\x80\xa8 \xf0\x9f\x98\x80";
  doc["text"] = std::string(kText, sizeof kText - 1);
  doc["nested"].push_back(Json::array());
  doc["nested"].push_back(Json::object());
  doc["nested"].push_back(nullptr);
  doc["nested"].push_back(false);
  doc["\xe6\x97\xa5\xe6\x9c\xac"] = "key in CJK";
  write_file_atomically(dir / "ours.json", doc.dump(2));
  const std::string script =
      "import json, math, struct\n"
      "d = json.load(open(r'" + dir / "ours.json" + "', encoding='utf-8'))\n"
      "def same(a, b): return type(a) is type(b) and (struct.pack('<d', a) == struct.pack('<d', b) "
      "if isinstance(a, float) else a == b)\n"
      "want = {'lr': 0.05, 'third': 1/3, 'one': 1.0, 'negzero': -0.0, 'tiny': 5e-324,\n"
      "        'huge': 1.7976931348623157e308, 'big': 9007199254740993, 'min': -2**63,\n"
      "        'text': 'q\"\\\\/\\n\\t\\x01\\x7f\\x00 caf\\u00e9 \\u2028 \\U0001F600',\n"
      "        'nested': [[], {}, None, False], '\\u65e5\\u672c': 'key in CJK'}\n"
      "assert d.keys() == want.keys(), (sorted(d), sorted(want))\n"
      "for k in want: assert same(d[k], want[k]), (k, d[k], want[k])\n"
      "open(r'" + dir / "ascii.json" + "', 'w').write(json.dumps(d, ensure_ascii=True))\n"
      "open(r'" + dir / "utf8.json" + "', 'w', encoding='utf-8').write(json.dumps(d, ensure_ascii=False))\n"
      "print('ok')\n";
  test::CommandResult r = test::run_python(script);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"ascii.json", "utf8.json"})
    EXPECT_EQ(Json::parse(read_file(dir / name), name).dump(2), doc.dump(2)) << name;
}

}  // namespace
}  // namespace mg
