#include "dataprep/synthetic/caption_family.h"

#include <cctype>
#include <set>
#include <utility>
#include <vector>

namespace mg {
namespace {

// Lower-case words, split at anything not a letter ("side-steps" is "side", "steps").
std::set<std::string> words_of(const std::string& text) {
  std::set<std::string> words;
  std::string w;
  for (char c : text + " ") {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      w += char(std::tolower(static_cast<unsigned char>(c)));
    } else if (!w.empty()) {
      words.insert(w);
      w.clear();
    }
  }
  return words;
}

}  // namespace

std::string caption_family(const std::string& caption) {
  // Checked in this order: a family's words may appear in a later family's captions only.
  static const std::vector<std::pair<std::string, std::vector<std::string>>> kWords = {
      {"wave", {"wave", "waves", "waving"}},
      {"kick", {"kick", "kicks", "kicking"}},
      {"punch", {"punch", "punches", "punching", "boxes", "boxing"}},
      {"squat", {"squat", "squats", "squatting", "crouch", "crouches", "crouching", "knees"}},
      {"raise_arms", {"arms", "reaches", "overhead"}},
      {"jump", {"jump", "jumps", "jumping", "hop", "hops", "hopping", "leap", "leaps", "leaping"}},
      {"run", {"run", "runs", "running", "jog", "jogs", "jogging", "sprint", "sprints", "sprinting"}},
      {"sidestep", {"sideways", "side", "shuffles", "shuffling", "sidestep", "sidesteps"}},
      {"turn", {"turn", "turns", "turning", "spins", "spin", "spinning"}},
      {"walk", {"walk", "walks", "walking", "steps"}}};
  const std::set<std::string> words = words_of(caption);
  for (const auto& [family, names] : kWords)
    for (const std::string& n : names)
      if (words.count(n)) return family;
  return "";
}

}  // namespace mg
