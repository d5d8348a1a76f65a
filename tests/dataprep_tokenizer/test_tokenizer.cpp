// The wrapper against the real LLaMA tokenizer (fixtures/llama/tokenizer.model, read in
// place). Expected values come from PROVENANCE.md (ids, vocab) and from the widely
// published LLaMA encoding of "Hello world" ([1, 15043, 3186] with BOS).
#include <fstream>

#include "core/error.h"
#include "core/sha256.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

std::string llama_model() { return test::fixture("llama/tokenizer.model"); }

TEST(Tokenizer, LlamaSpecialIdsAndVocab) {
  MG_REQUIRE_FIXTURES();
  Tokenizer t(llama_model());
  EXPECT_EQ(t.bos_id(), 1);
  EXPECT_EQ(t.eos_id(), 2);
  EXPECT_EQ(t.pad_id(), -1);
  EXPECT_EQ(t.unk_id(), 0);
  EXPECT_EQ(t.vocab_size(), 32000);
  EXPECT_EQ(t.piece(0), "<unk>");
  EXPECT_EQ(t.piece(1), "<s>");
  EXPECT_EQ(t.piece(2), "</s>");
  EXPECT_EQ(t.piece(3), "<0x00>");
  EXPECT_EQ(t.piece(29871), "\xE2\x96\x81");  // "▁"
  EXPECT_EQ(t.sha256(), "9e556afd44213b6bd1be2b850ebbbd98f5481437a8021afaf58ee7fb1818d347");
}

TEST(Tokenizer, KnownEncodings) {
  MG_REQUIRE_FIXTURES();
  Tokenizer t(llama_model());
  EXPECT_EQ(t.encode("Hello world"), (std::vector<int>{15043, 3186}));
  EXPECT_EQ(t.decode({15043, 3186}), "Hello world");
  EXPECT_EQ(t.encode(""), std::vector<int>{});
}

TEST(Tokenizer, DigitsAreSplitOnePerToken) {
  MG_REQUIRE_FIXTURES();
  Tokenizer t(llama_model());
  // "315,91,406": the dummy prefix makes a lone "▁", then one token per character.
  std::vector<int> ids = t.encode("315,91,406");
  ASSERT_EQ(ids.size(), 11u);
  EXPECT_EQ(ids[0], 29871);
  const std::string text = "315,91,406";
  for (size_t i = 0; i < text.size(); ++i) EXPECT_EQ(t.piece(ids[i + 1]), text.substr(i, 1));
  // Each digit has exactly one id wherever it appears.
  for (char d = '0'; d <= '9'; ++d) {
    std::vector<int> a = t.encode(std::string("x") + d + d + d);
    ASSERT_EQ(a.size(), 4u) << d;
    EXPECT_EQ(a[1], a[2]);
    EXPECT_EQ(a[2], a[3]);
    EXPECT_EQ(t.piece(a[1]), std::string(1, d));
  }
}

TEST(Tokenizer, DecodeRoundTripsText) {
  MG_REQUIRE_FIXTURES();
  Tokenizer t(llama_model());
  const std::string s = "### Response:\n12,7,511</Motion Token> é ∑";
  EXPECT_EQ(t.decode(t.encode(s)), s);
}

TEST(Tokenizer, MissingFileIsBadInput) {
  test::TempDir dir;
  try {
    Tokenizer t(dir / "nope.model");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find("nope.model"), std::string::npos) << e.what();
  }
}

TEST(Tokenizer, FileThatIsNotAModelIsBadInput) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"text.model", "this is a text file, not a protobuf\n"},
      {"empty.model", ""},
      {"hdf5.model", std::string("\x89HDF\r\n\x1a\n", 8) + std::string(200, '\0')}};
  for (const auto& [name, content] : files) {
    std::ofstream(dir / name, std::ios::binary) << content;
    try {
      Tokenizer t(dir / name);
      FAIL() << name << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), 2) << name;
      EXPECT_NE(std::string(e.what()).find("not a SentencePiece model"), std::string::npos)
          << e.what();
      EXPECT_EQ(e.file_path(), dir / name);
    }
  }
}

TEST(Tokenizer, DecodeRejectsIdsOutsideTheVocabulary) {
  MG_REQUIRE_FIXTURES();
  Tokenizer t(llama_model());
  EXPECT_THROW(t.decode({15043, 32000}), Error);
  EXPECT_THROW(t.decode({-1}), Error);
}

}  // namespace
}  // namespace mg
