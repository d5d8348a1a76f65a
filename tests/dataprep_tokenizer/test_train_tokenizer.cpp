// train_tokenizer: a few hundred caption-like sentences -> a BPE model with LLaMA's id
// convention, one token per digit, byte fallback, and the same bytes on every run.
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/tokenizer/model_proto.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// 300 sentences built from small word lists, plus code strings like the answers.
std::vector<std::string> corpus() {
  const char* who[] = {"a person", "a man", "someone", "the figure", "a woman"};
  const char* verb[] = {"walks", "runs", "jumps", "turns", "waves", "kicks"};
  const char* how[] = {"forward", "slowly", "in a circle", "to the left", "backwards"};
  std::vector<std::string> s;
  for (int i = 0; i < 300; ++i) {
    std::string line = std::string(who[i % 5]) + " " + verb[(i / 5) % 6] + " " + how[(i / 30) % 5] + ".";
    if (i % 3 == 0) line += "<Motion Token>" + std::to_string(i % 512) + "," + std::to_string((i * 7) % 512) + "</Motion Token>";
    s.push_back(line);
  }
  return s;
}

TEST(TrainTokenizer, LlamaIdsDigitsAndRoundTrip) {
  test::TempDir dir;
  train_tokenizer(corpus(), dir / "demo", TokenizerTrainOptions{});
  Tokenizer t(dir / "demo.model");
  EXPECT_EQ(t.unk_id(), 0);
  EXPECT_EQ(t.bos_id(), 1);
  EXPECT_EQ(t.eos_id(), 2);
  EXPECT_EQ(t.pad_id(), -1);
  EXPECT_EQ(t.piece(0), "<unk>");
  EXPECT_EQ(t.piece(1), "<s>");
  EXPECT_EQ(t.piece(2), "</s>");
  EXPECT_LE(t.vocab_size(), 512);
  EXPECT_GT(t.vocab_size(), 259);  // 3 specials + 256 byte pieces + merges
  // Digits never merge, even "11" and "511" that occur often in the corpus.
  const std::string codes = "511,11,0,123456789";
  std::vector<int> ids = t.encode(codes);
  for (int id : ids) {
    std::string p = t.piece(id);
    if (p.find_first_of("0123456789") != std::string::npos) {
      EXPECT_EQ(p.size(), 1u) << p;
    }
  }
  EXPECT_EQ(t.decode(ids), codes);
  // Byte fallback: a character absent from the corpus still round-trips.
  EXPECT_EQ(t.decode(t.encode("a person dances ✓")), "a person dances ✓");
}

TEST(TrainTokenizer, DeterministicBytes) {
  test::TempDir dir;
  train_tokenizer(corpus(), dir / "a", TokenizerTrainOptions{});
  train_tokenizer(corpus(), dir / "b", TokenizerTrainOptions{});
  EXPECT_EQ(read_file(dir / "a.model"), read_file(dir / "b.model"));
}

TEST(TrainTokenizer, EmptyCorpusIsBadInputAndWritesNothing) {
  test::TempDir dir;
  EXPECT_THROW(train_tokenizer({}, dir / "none", TokenizerTrainOptions{}), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "none.model"));
}

TEST(TrainTokenizer, VocabTooSmallForByteFallbackIsBadInput) {
  test::TempDir dir;
  TokenizerTrainOptions o;
  o.vocab_size = 100;  // below the 256 byte pieces
  try {
    train_tokenizer(corpus(), dir / "small", o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "small.model"));
  EXPECT_FALSE(std::filesystem::exists(dir / "small.vocab"));
}

// Whole pieces with a comma (the demo's ",c" code pieces) are trained through a stand-in
// character, yet the model holds them with the comma, as SentencePiece itself reads it.
TEST(TrainTokenizer, WholePiecesMayHoldCommas) {
  test::TempDir dir;
  TokenizerTrainOptions o;
  o.whole_pieces = code_pieces(512);
  o.vocab_size = 1400;
  std::vector<std::string> sentences = corpus();
  sentences.push_back("a person walks, then turns, and stops.");
  train_tokenizer(sentences, dir / "codes", o);
  Tokenizer t(dir / "codes.model");
  std::vector<std::string> pieces;
  for (int id : t.encode("12,40,301,7")) pieces.push_back(t.piece(id));
  if (!pieces.empty() && pieces.front() == "\xe2\x96\x81") pieces.erase(pieces.begin());  // the dummy prefix
  EXPECT_EQ(pieces, (std::vector<std::string>{"12", ",40", ",301", ",7"}));
  // A comma outside a code list is an ordinary piece again, and every text round-trips.
  const std::string caption = "a person walks, then turns, and stops.";
  EXPECT_EQ(t.decode(t.encode(caption)), caption);
  for (int id : t.encode(caption)) EXPECT_EQ(t.piece(id).find("\xee\x80\x80"), std::string::npos);
  EXPECT_EQ(t.decode(t.encode("<Motion Token>5,511</Motion Token>")), "<Motion Token>5,511</Motion Token>");
  bool comma_piece = false;
  for (int id = 0; id < t.vocab_size(); ++id) comma_piece = comma_piece || t.piece(id) == ",";
  EXPECT_TRUE(comma_piece);
  // The stand-in itself in the corpus would be ambiguous: refused, nothing written.
  sentences.push_back("odd \xee\x80\x80 text");
  EXPECT_THROW(train_tokenizer(sentences, dir / "odd", o), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "odd.model"));
}

// The ModelProto edit reads the wire format strictly: a cut model is an error, not a
// silently shorter one; an edit that changes nothing gives the same bytes.
TEST(TrainTokenizer, ModelProtoEditIsExactAndStrict) {
  test::TempDir dir;
  train_tokenizer(corpus(), dir / "m", TokenizerTrainOptions{});
  const std::string proto = read_file(dir / "m.model");
  EXPECT_EQ(replace_in_model_proto(proto, "\xee\x80\x80", ","), proto);
  const std::string renamed = replace_in_model_proto(proto, "walks", "strides");
  write_file_atomically(dir / "r.model", renamed);
  Tokenizer t(dir / "r.model");
  bool found = false;
  for (int id = 0; id < t.vocab_size(); ++id) found = found || t.piece(id).find("strides") != std::string::npos;
  EXPECT_TRUE(found);
  // Every top-level field is a message, so one byte less always cuts the last one short.
  EXPECT_THROW(replace_in_model_proto(proto.substr(0, proto.size() - 1), "a", "b"), Error);
}

}  // namespace
}  // namespace mg
