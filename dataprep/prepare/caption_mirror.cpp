#include "dataprep/prepare/caption_mirror.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace mg {

namespace {

// Lower-case word -> its mirror.
const std::map<std::string, std::string>& swaps() {
  static const std::map<std::string, std::string> m{
      {"left", "right"},          {"right", "left"},
      {"leftward", "rightward"},  {"rightward", "leftward"},
      {"leftwards", "rightwards"}, {"rightwards", "leftwards"},
      {"clockwise", "counterclockwise"}, {"counterclockwise", "clockwise"},
      {"counter-clockwise", "clockwise"}, {"anticlockwise", "clockwise"},
      {"anti-clockwise", "clockwise"}};
  return m;
}

bool word_char(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '-'; }

// The mirror of one word, keeping a leading capital / all-caps spelling.
std::string swap_word(const std::string& w) {
  std::string lower;
  for (char c : w) lower += char(std::tolower(static_cast<unsigned char>(c)));
  auto it = swaps().find(lower);
  if (it == swaps().end()) return w;
  std::string out = it->second;
  bool all_caps = w.size() > 1 && std::all_of(w.begin(), w.end(), [](char c) {
    return !std::isalpha(static_cast<unsigned char>(c)) || std::isupper(static_cast<unsigned char>(c));
  });
  if (all_caps)
    for (char& c : out) c = char(std::toupper(static_cast<unsigned char>(c)));
  else if (std::isupper(static_cast<unsigned char>(w[0])))
    out[0] = char(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

// Applies swap_word to every run of word characters; a trailing '-' is not part of a word.
std::string swap_words(const std::string& text) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    if (!word_char(text[i])) {
      out += text[i++];
      continue;
    }
    size_t j = i;
    while (j < text.size() && word_char(text[j])) ++j;
    out += swap_word(text.substr(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace

std::string mirror_caption_text(const std::string& text) { return swap_words(text); }

Caption mirror_caption(const Caption& c) {
  Caption m = c;
  m.text = swap_words(c.text);
  // "left/ADJ" -> "right/ADJ": the POS tags are upper-case words that never swap.
  m.tokens = swap_words(c.tokens);
  return m;
}

std::vector<Caption> mirror_captions(const std::vector<Caption>& captions) {
  std::vector<Caption> out;
  out.reserve(captions.size());
  for (const Caption& c : captions) out.push_back(mirror_caption(c));
  return out;
}

}  // namespace mg
