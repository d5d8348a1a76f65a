#include "trainer/generate/key_candidates.h"

#include <tuple>

#include "core/error.h"
#include "trainer/generate/sample_writer.h"
#include "trainer/vqvae/decode.h"

namespace mg {

KeyCandidateScore score_key_candidate(const std::vector<int64_t>& codes, bool parsed,
                                      const std::vector<int64_t>& keys, const MotionDecoder& decoder) {
  KeyCandidateScore s;
  s.parsed = parsed;
  if (codes.empty()) return s;
  const std::vector<int64_t> places = key_windows(codes, keys);
  s.keys_placed = places.size();
  if (places.empty()) return s;
  const std::vector<double> d = decoder.round_trip_distance(codes);
  for (int64_t p : places) s.distance += d[size_t(p)] / double(places.size());
  return s;
}

size_t best_key_candidate(const std::vector<KeyCandidateScore>& scores) {
  if (scores.empty()) throw internal_error("best_key_candidate: no candidates");
  auto rank = [](const KeyCandidateScore& s) { return std::make_tuple(-int64_t(s.keys_placed), !s.parsed, s.distance); };
  size_t best = 0;
  for (size_t i = 1; i < scores.size(); ++i)
    if (rank(scores[i]) < rank(scores[best])) best = i;
  return best;
}

}  // namespace mg
