#pragma once
// Helpers of the AMASS tests: the NumPy reference (amass_reference.py) as a command, and
// reading its .npy outputs.
#include <string>
#include <vector>

#include "tests/common/test_env.h"

namespace mg::test {

// Runs `amass_reference.py <args>`; fails the test (and returns false) on a non-zero exit.
bool amass_reference(const std::string& args);
// A synthetic SMPL-H model at `path` (seed `seed`), from the real SMPL-H frame fixture.
bool make_body_model(const std::string& path, int seed);
// Largest |a - b| of two equally long arrays (+inf when the lengths differ).
double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace mg::test
