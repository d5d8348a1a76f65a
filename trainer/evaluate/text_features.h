#pragma once
// Text side of the T2M evaluator (MOTIONGPT_REFERENCE.md 7.2): the caption's pre-tagged
// "word/POS" tokens -> GloVe word vectors (300) + POS one-hots (15), wrapped as
// sos/OTHER ... eos/OTHER, cut to 20 words, padded with unk/OTHER to 22 entries.
// Words of the VIP lists of text-to-motion's word_vectorizer take their VIP class.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mg {

class WordVectors {
 public:
  // `vectors`: (V, 300) .npy; `words`: V lines, one word each (convert the released
  // our_vab_words.pkl once, see README). mg::Error naming the file on a mismatch.
  WordVectors(const std::string& vectors, const std::string& words);
  int dim() const { return dim_; }
  // Vector of `word`, or nullptr when unknown.
  const float* find(const std::string& word) const;

 private:
  int dim_ = 0;
  std::vector<float> data_;
  std::map<std::string, int64_t> index_;
};

struct EncodedText {
  std::vector<float> words;  // (22, dim)
  std::vector<float> pos;    // (22, 15)
  int64_t length = 0;        // tokens before padding (sos and eos included)
};

// The 15 POS classes in the evaluator's order.
const std::vector<std::string>& evaluator_pos_classes();
// Class index of a token: VIP class for VIP words, else its POS tag if known, else OTHER.
int pos_class(const std::string& word, const std::string& pos);
// Encodes "a/DET man/NOUN kick/VERB ..." ; mg::Error when a token lacks its "/POS".
EncodedText encode_caption_tokens(const std::string& tokens, const WordVectors& wv,
                                  int max_words = 20);

}  // namespace mg
