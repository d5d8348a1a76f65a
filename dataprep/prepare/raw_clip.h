#pragma once
// A clip as the readers deliver it, before feature extraction: joint positions on the
// target skeleton's joint order (Y up, metres for HumanML3D/BVH/synthetic, MMM units for
// KIT) plus its captions. Readers of every source (HumanML3D/KIT layouts, BVH, synthetic)
// produce RawClips; `prepare` turns them into features.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct Caption {
  std::string text;     // the sentence, e.g. "a person walks forward."
  std::string tokens;   // HumanML3D "word/POS ..." field (may be empty)
  double start = 0.0;   // seconds; start == end == 0 means the whole clip
  double end = 0.0;
};

struct RawClip {
  std::string id;                 // e.g. "000021", "M000021", "walk_0003"
  int64_t frames = 0;             // T
  int joints = 0;                 // J (22 HumanML3D / 21 KIT)
  std::vector<double> positions;  // (T, J, 3) row-major
  std::vector<Caption> captions;
  std::string source_file;        // for error messages
};

// A clip whose features are given directly (HumanML3D `new_joint_vecs` input).
struct FeatureClip {
  std::string id;
  int64_t rows = 0;               // R = T - 1
  int dim = 0;                    // D (263 / 251)
  std::vector<float> features;    // (R, D) row-major
  std::vector<Caption> captions;
  std::string source_file;
};

}  // namespace mg
