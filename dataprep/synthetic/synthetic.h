#pragma once
// A procedural, deterministic motion dataset for the demo and the tests.
//
// Ten action families: walk, run, jump, turn, sidestep, wave, squat, kick, punch, raise
// arms. Each clip draws parameters (direction, speed, repetitions, side, turn angle, ...)
// from a per-clip random stream seeded by (SyntheticOptions.seed, family, index), builds
// the motion by forward kinematics of joint angles (smooth periodic hip/knee/shoulder/
// elbow swings, root trajectory from speed and heading, feet kept at the ground) on the
// HumanML3D target skeleton (bone lengths of humanml3d_target_offsets(), rest directions
// of smpl22_rest_direction()), at 20 fps, 60-196 frames (at least 3 s, so every clip
// survives the 40-row loader filter with room to crop). Every discrete parameter (family,
// direction, pace, side, repetitions, turn angle, squat depth, jump kind, arm-raise kind)
// appears in the captions (2-3 paraphrases per clip), so text determines motion: "a person
// walks forward slowly", "someone waves with the left hand three times". Small continuous
// jitter (speed +-8%, jump height, step length, wave rate) is not captioned.
//
// Left is the body's +X when it faces +Z (docs/motion-representation.md#conventions); "turns
// left" raises the heading. Start heading and position are random and not captioned (prepare
// removes them). 29k clips (HumanML3D size, 2.6M frames) are generated in seconds on one core
// (bench/README.md). Held all at once they take ~1.4 GB of doubles: stream with
// synthetic_clip() for large runs.
#include <map>
#include <string>
#include <vector>

#include "dataprep/prepare/prepare_options.h"
#include "dataprep/prepare/raw_clip.h"

namespace mg {

struct SyntheticDataset {
  std::vector<RawClip> clips;  // ids "<family>_<index:04d>", e.g. "walk_0003"; copies of
                               // train clips (framings > 1) "walk_0003_f1", ...
  // "train" / "val" / "test" -> clip ids. Per family, a seeded shuffle puts
  // round(n * val_fraction) clips in val, as many in test, the rest in train.
  std::map<std::string, std::vector<std::string>> splits;
};

// The family names, in generation order (ids use them as prefixes).
const std::vector<std::string>& synthetic_families();

// opts.clips_per_family clips of every family. Same options -> identical output.
// Throws mg::Error (BadInput) for clips_per_family < 1 or val_fraction outside [0, 0.5).
SyntheticDataset generate_synthetic_dataset(const SyntheticOptions& opts);
// The clips alone.
std::vector<RawClip> generate_synthetic(const SyntheticOptions& opts);

// For streaming or parallel generation (e.g. a 29k-clip run without holding every clip):
// the number of clips (families x clips_per_family, plus framings - 1 copies of each
// train clip), clip k of the generation order (family by family, index by index, an
// index's copies one after the other; each clip depends only on the options and k), and
// the split assignment alone (no motion generated). Same validation
// errors as generate_synthetic_dataset; k out of range -> mg::Error (Internal).
int64_t synthetic_clip_count(const SyntheticOptions& opts);
RawClip synthetic_clip(const SyntheticOptions& opts, int64_t k);
std::map<std::string, std::vector<std::string>> synthetic_splits(const SyntheticOptions& opts);

}  // namespace mg
