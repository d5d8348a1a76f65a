#pragma once
// Helpers shared by the BVH tests: a tiny valid BVH text and a python FK oracle.
#include <string>
#include <vector>

namespace mg::test {

// Parents of the 22 HumanML3D joints, written out here as the tests' own truth.
inline constexpr int kParents[22] = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};

// A two-joint BVH (root with 6 channels, one child with 3, one End Site, 2 frames).
// Lines: 9 = the child's CHANNELS, 17 = Frames, 19/20 = the frame lines.
std::string tiny_bvh();

// Global joint positions (F, J, 3) of `frames` of a BVH file, computed by an independent
// python3 parser + scipy intrinsic-Euler FK (the BVH standard). Empty if it failed;
// `log` gets python's output.
std::vector<double> python_bvh_fk(const std::string& path, const std::vector<int>& frames,
                                  std::string* log);

}  // namespace mg::test
