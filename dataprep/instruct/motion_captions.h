#pragma once
// The part of motions.h5 the instruction builder needs: fps, the clip count and the
// captions with their time spans. Read on its own because read_motions() also loads
// /features (gigabytes for HumanML3D), which instruct never looks at.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct MotionCaptions {
  double fps = 20;
  int64_t clips = 0;                // rows of /ids
  std::vector<std::string> text;    // (C)
  std::vector<int32_t> motion;      // (C) clip index
  std::vector<double> start, end;   // (C) seconds; 0,0 = the whole clip
  int64_t size() const { return int64_t(text.size()); }
};

// Reads and validates (format, version, fps > 0, caption arrays of one length, clip
// indices in range). A file without captions is an mg::Error (BadInput) naming it:
// instruction data cannot be made from it.
MotionCaptions read_motion_captions(const std::string& path);

}  // namespace mg
