// Mirroring (docs/motion-representation.md#mirroring): x negation + left/right swap on raw joints.
#include "dataprep/motion/mirror.h"

#include <utility>

#include "core/error.h"
#include "dataprep/motion/skeleton.h"

namespace mg {

std::vector<std::array<int, 2>> mirror_pairs_for(int joints) {
  if (joints == 21) return kit_skeleton().mirror_pairs;
  std::vector<std::array<int, 2>> pairs = humanml3d_skeleton().mirror_pairs;
  if (joints == 22 || joints == 24) return pairs;  // upstream swaps no hands for <= 24
  if (joints == 52) {
    // SMPL-H hands: 22-36 left index, middle, pinky, ring, thumb (3 joints each), 37-51
    // the same fingers of the right hand. Finger k pairs with finger k (not the
    // upstream chain-list pairing, which only gets the middle fingers right).
    for (int i = 0; i < 15; ++i) pairs.push_back({22 + i, 37 + i});
    return pairs;
  }
  throw bad_input("cannot mirror joints arrays with " + std::to_string(joints) +
                  " joints per frame")
      .hint("supported: 21 (KIT-ML), 22 / 24 (SMPL body), 52 (SMPL-H)");
}

void mirror_joints(double* positions, int64_t frames, int joints) {
  const auto pairs = mirror_pairs_for(joints);
  for (int64_t t = 0; t < frames; ++t) {
    double* p = positions + t * joints * 3;
    for (int j = 0; j < joints; ++j) p[3 * j] = -p[3 * j];
    for (const auto& pr : pairs)
      for (int c = 0; c < 3; ++c) std::swap(p[3 * pr[0] + c], p[3 * pr[1] + c]);
  }
}

std::vector<double> mirrored_joints(const std::vector<double>& positions, int64_t frames,
                                    int joints) {
  if (positions.size() != size_t(frames) * size_t(joints) * 3)
    throw bad_input("mirror: " + std::to_string(positions.size()) + " values is not " +
                    std::to_string(frames) + " frames x " + std::to_string(joints) +
                    " joints x 3");
  std::vector<double> out = positions;
  mirror_joints(out.data(), frames, joints);
  return out;
}

std::string mirrored_id(const std::string& id) { return "M" + id; }

}  // namespace mg
