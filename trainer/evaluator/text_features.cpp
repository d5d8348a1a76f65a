#include "trainer/evaluator/text_features.h"

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "dataprep/npy/npy.h"

namespace mg {
namespace {

// text-to-motion utils/word_vectorizer.py: the VIP word lists.
const std::map<std::string, std::set<std::string>>& vip_lists() {
  static const std::map<std::string, std::set<std::string>> lists = {
      {"Loc_VIP", {"left", "right", "clockwise", "counterclockwise", "anticlockwise", "forward",
                   "back", "backward", "up", "down", "straight", "curve"}},
      {"Body_VIP", {"arm", "chin", "foot", "feet", "face", "hand", "mouth", "leg", "waist", "eye",
                    "knee", "shoulder", "thigh"}},
      {"Obj_VIP", {"stair", "dumbbell", "chair", "window", "floor", "car", "ball", "handrail",
                   "baseball", "basketball"}},
      {"Act_VIP", {"walk", "run", "swing", "pick", "bring", "kick", "put", "squat", "throw", "hop",
                   "dance", "jump", "turn", "stumble", "stop", "sit", "lift", "lower", "raise",
                   "wash", "stand", "kneel", "stroll", "rub", "bend", "balance", "flap", "jog",
                   "shuffle", "lean", "rotate", "spin", "spread", "climb"}},
      {"Desc_VIP", {"slowly", "carefully", "fast", "careful", "slow", "quickly", "happy", "angry",
                    "sad", "happily", "angrily", "sadly"}}};
  return lists;
}

}  // namespace

const std::vector<std::string>& evaluator_pos_classes() {
  static const std::vector<std::string> c = {"VERB", "NOUN", "DET", "ADP", "NUM", "AUX", "PRON", "ADJ",
                                             "ADV", "Loc_VIP", "Body_VIP", "Obj_VIP", "Act_VIP",
                                             "Desc_VIP", "OTHER"};
  return c;
}

int pos_class(const std::string& word, const std::string& pos) {
  const auto& classes = evaluator_pos_classes();
  std::string cls = pos;
  for (const auto& [name, words] : vip_lists())
    if (words.count(word)) cls = name;
  for (size_t i = 0; i < classes.size(); ++i)
    if (classes[i] == cls) return int(i);
  return int(classes.size()) - 1;  // OTHER
}

WordVectors::WordVectors(const std::string& vectors, const std::string& words) {
  std::vector<int64_t> shape;
  data_ = read_npy_f32(vectors, &shape);
  if (shape.size() != 2) throw bad_input("expected a (V, dim) matrix").file(vectors).field("shape");
  dim_ = int(shape[1]);
  std::ifstream in(words);
  if (!in) throw bad_input("cannot open word list").file(words);
  std::string w;
  for (int64_t i = 0; std::getline(in, w); ++i) index_.emplace(w, i);
  if (int64_t(index_.size()) != shape[0])
    throw bad_input("word list has " + std::to_string(index_.size()) + " distinct words, the vectors " +
                    std::to_string(shape[0]) + " rows").file(words);
  if (!index_.count("unk")) throw bad_input("word list lacks 'unk'").file(words);
}

WordVectors::WordVectors(std::vector<std::string> words, std::vector<float> data, int dim)
    : dim_(dim), data_(std::move(data)) {
  for (size_t i = 0; i < words.size(); ++i) index_.emplace(words[i], int64_t(i));
  if (index_.size() != words.size() || data_.size() != words.size() * size_t(dim) || !index_.count("unk"))
    throw internal_error("word vectors: duplicate words, a size mismatch or no 'unk'");
}

const float* WordVectors::find(const std::string& word) const {
  auto it = index_.find(word);
  return it == index_.end() ? nullptr : data_.data() + it->second * dim_;
}

std::vector<std::string> WordVectors::words() const {
  std::vector<std::string> out(index_.size());
  for (const auto& [w, i] : index_) out[size_t(i)] = w;
  return out;
}

const float* WordVectors::find_row(int64_t row) const { return data_.data() + row * dim_; }

int64_t WordVectors::index_of(const std::string& word) const {
  auto it = index_.find(word);
  return it == index_.end() ? -1 : it->second;
}

std::vector<TaggedWord> caption_words(const std::string& text, const std::string& tokens) {
  std::vector<TaggedWord> out;
  if (!tokens.empty()) {
    std::istringstream ss(tokens);
    for (std::string t; ss >> t;) {
      auto slash = t.rfind('/');
      if (slash == std::string::npos || slash == 0)
        throw bad_input("caption token '" + t + "' is not word/POS").field("captions/tokens");
      out.push_back({t.substr(0, slash), t.substr(slash + 1)});
    }
    return out;
  }
  std::string word;
  for (size_t i = 0; i <= text.size(); ++i) {
    const unsigned char ch = i < text.size() ? static_cast<unsigned char>(text[i]) : ' ';
    if (std::isalnum(ch) || ch >= 0x80) {
      word += char(ch < 0x80 ? std::tolower(ch) : ch);
    } else if (!word.empty()) {
      out.push_back({word, "OTHER"});
      word.clear();
    }
  }
  return out;
}

EncodedIds encode_caption_ids(const std::vector<TaggedWord>& words, const WordVectors& wv, int max_words) {
  std::vector<TaggedWord> items = {{"sos", "OTHER"}};
  for (size_t i = 0; i < words.size() && int(i) < max_words; ++i) items.push_back(words[i]);
  items.push_back({"eos", "OTHER"});
  EncodedIds e;
  e.length = int64_t(items.size());
  while (int(items.size()) < max_words + 2) items.push_back({"unk", "OTHER"});
  const int classes = int(evaluator_pos_classes().size());
  e.pos.assign(items.size() * size_t(classes), 0.f);
  const int64_t unk = wv.index_of("unk");
  for (size_t i = 0; i < items.size(); ++i) {
    const int64_t id = wv.index_of(items[i].word);
    e.ids.push_back(id < 0 ? unk : id);
    e.pos[i * size_t(classes) + size_t(id < 0 ? classes - 1 : pos_class(items[i].word, items[i].pos))] = 1.f;
  }
  return e;
}

EncodedText encode_caption(const std::vector<TaggedWord>& words, const WordVectors& wv, int max_words) {
  EncodedIds ids = encode_caption_ids(words, wv, max_words);
  EncodedText e;
  e.length = ids.length;
  e.pos = std::move(ids.pos);
  const int d = wv.dim();
  e.words.resize(ids.ids.size() * size_t(d));
  for (size_t i = 0; i < ids.ids.size(); ++i) {
    const float* v = wv.find_row(ids.ids[i]);
    std::copy(v, v + d, e.words.begin() + long(i * size_t(d)));
  }
  return e;
}

}  // namespace mg
