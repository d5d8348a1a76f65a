#include "tests/dataprep_amass/amass_test_util.h"

#include <cmath>
#include <limits>

namespace mg::test {

bool amass_reference(const std::string& args) {
  const CommandResult r =
      run_command(python_exe() + " " + source_dir() + "/tests/dataprep_amass/amass_reference.py " + args);
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
  return r.exit_code == 0;
}

bool make_body_model(const std::string& path, int seed) {
  return amass_reference("model " + fixture("skeleton/000021_frame0_smplh52_joints.npy") + " " + path +
                         " --seed " + std::to_string(seed));
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace mg::test
