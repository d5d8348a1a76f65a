#include "trainer/evaluate/text_features.h"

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

const float* WordVectors::find(const std::string& word) const {
  auto it = index_.find(word);
  return it == index_.end() ? nullptr : data_.data() + it->second * dim_;
}

EncodedText encode_caption_tokens(const std::string& tokens, const WordVectors& wv, int max_words) {
  std::vector<std::pair<std::string, std::string>> items;
  std::istringstream ss(tokens);
  for (std::string t; ss >> t;) {
    auto slash = t.rfind('/');
    if (slash == std::string::npos || slash == 0)
      throw bad_input("caption token '" + t + "' is not word/POS").field("captions/tokens");
    items.emplace_back(t.substr(0, slash), t.substr(slash + 1));
  }
  if (int(items.size()) > max_words) items.resize(size_t(max_words));
  items.insert(items.begin(), {"sos", "OTHER"});
  items.push_back({"eos", "OTHER"});
  EncodedText e;
  e.length = int64_t(items.size());
  while (int(items.size()) < max_words + 2) items.push_back({"unk", "OTHER"});
  const int d = wv.dim(), classes = int(evaluator_pos_classes().size());
  e.words.assign(items.size() * size_t(d), 0.f);
  e.pos.assign(items.size() * size_t(classes), 0.f);
  for (size_t i = 0; i < items.size(); ++i) {
    const float* v = wv.find(items[i].first);
    const int cls = v ? pos_class(items[i].first, items[i].second) : classes - 1;
    if (!v) v = wv.find("unk");
    std::copy(v, v + d, e.words.begin() + long(i * size_t(d)));
    e.pos[i * size_t(classes) + size_t(cls)] = 1.f;
  }
  return e;
}

}  // namespace mg
