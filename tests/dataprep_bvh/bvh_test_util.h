#pragma once
// Helpers shared by the BVH tests: a tiny valid BVH text and a python FK oracle.
#include <string>
#include <vector>

namespace mg::test {

// A two-joint BVH (root with 6 channels, one child with 3, one End Site, 2 frames).
// Lines: 9 = the child's CHANNELS, 17 = Frames, 19/20 = the frame lines.
std::string tiny_bvh();

// Global joint positions (F, J, 3) of `frames` of a BVH file, computed by an independent
// python3 parser + scipy intrinsic-Euler FK (the BVH standard). Empty if it failed;
// `log` gets python's output.
std::vector<double> python_bvh_fk(const std::string& path, const std::vector<int>& frames,
                                  std::string* log);

}  // namespace mg::test
