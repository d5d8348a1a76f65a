#pragma once
// Text side of the T2M evaluator (docs/method.md#the-evaluator): a caption's words with
// their POS tags -> word vectors (GloVe 300-d, or learned by evaluator-train) + POS
// one-hots (15), wrapped as sos/OTHER ... eos/OTHER, cut to 20 words, padded with
// unk/OTHER to 22 entries. Words of the VIP lists of text-to-motion's word vectorizer
// take their VIP class. HumanML3D captions come pre-tagged ("word/POS ..."); captions
// without tags (synthetic, BVH, KIT-style custom data) are split into lower-case words
// tagged OTHER (their VIP class still applies).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mg {

class WordVectors {
 public:
  // `vectors`: (V, dim) .npy; `words`: V lines, one word each (convert the released
  // our_vab_words.pkl once, see README). mg::Error naming the file on a mismatch.
  WordVectors(const std::string& vectors, const std::string& words);
  // In memory (evaluator-train): `data` is (words.size(), dim) row-major.
  WordVectors(std::vector<std::string> words, std::vector<float> data, int dim);
  int dim() const { return dim_; }
  // Vector of `word`, or nullptr when unknown.
  const float* find(const std::string& word) const;
  // Row of `word` (-1 when unknown), and a row's vector.
  int64_t index_of(const std::string& word) const;
  const float* find_row(int64_t row) const;
  const std::vector<float>& data() const { return data_; }  // (size(), dim)
  // The words in row order.
  std::vector<std::string> words() const;
  int64_t size() const { return int64_t(index_.size()); }

 private:
  int dim_ = 0;
  std::vector<float> data_;
  std::map<std::string, int64_t> index_;
};

struct TaggedWord {
  std::string word, pos;
};

// The words of a caption: its "word/POS" tokens when given, else the lower-cased
// alphanumeric runs of `text` tagged OTHER. mg::Error (BadInput) when a token lacks its
// "/POS".
std::vector<TaggedWord> caption_words(const std::string& text, const std::string& tokens);

struct EncodedText {
  std::vector<float> words;  // (22, dim)
  std::vector<float> pos;    // (22, 15)
  int64_t length = 0;        // tokens before padding (sos and eos included)
};

// The 15 POS classes in the evaluator's order.
const std::vector<std::string>& evaluator_pos_classes();
// Class index of a token: VIP class for VIP words, else its POS tag if known, else OTHER.
int pos_class(const std::string& word, const std::string& pos);
// The evaluator's input for a caption as rows of `wv`: sos, the first max_words words
// (unknown ones as unk/OTHER), eos, then unk padding to max_words + 2 entries.
struct EncodedIds {
  std::vector<int64_t> ids;  // (max_words + 2) rows of wv
  std::vector<float> pos;    // (max_words + 2, 15) one-hots
  int64_t length = 0;        // entries before padding (sos and eos included)
};
EncodedIds encode_caption_ids(const std::vector<TaggedWord>& words, const WordVectors& wv, int max_words = 20);
// The same with the vectors themselves.
EncodedText encode_caption(const std::vector<TaggedWord>& words, const WordVectors& wv, int max_words = 20);

}  // namespace mg
