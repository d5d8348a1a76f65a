#pragma once
// Key prompts answered by several sampled candidates (generate.key_candidates,
// docs/method.md#key-candidates): the one kept is the one whose motion holds its keys
// best as the VQ-VAE itself judges it — each key's code decoded with its neighbours and
// encoded again lands nearest that code's codebook vector. Uses only the prompt's keys,
// never a ground truth.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mg {

class MotionDecoder;

struct KeyCandidateScore {
  size_t keys_placed = 0;  // keys found in order (condition_windows)
  bool parsed = false;     // strict parse and EOS
  double distance = 0;     // mean round-trip distance at the placed keys
};

// The score of one candidate; an answer without codes places no key.
KeyCandidateScore score_key_candidate(const std::vector<int64_t>& codes, bool parsed,
                                      const std::vector<int64_t>& keys, const MotionDecoder& decoder);

// The best of `scores` (non-empty): most keys placed, then parsed, then the smallest
// distance; the lowest index on ties, so one candidate is always the plain answer.
size_t best_key_candidate(const std::vector<KeyCandidateScore>& scores);

}  // namespace mg
