#pragma once
// Where `motiongpt` finds the shared libraries it loads at run time (dlopen): beside the
// executable in the build tree (build/bin/), in <prefix>/lib/motiongpt/ in an install
// (<prefix>/bin/motiongpt; pipeline/CMakeLists.txt installs them there). Both are
// relative to the executable, so an installed tree works wherever it is moved.
// Header-only: the launcher uses it without linking anything.
#include <string>
#include <vector>

namespace mg {

// The paths to try for the library file `name`, in order, given the folder of the
// running executable.
inline std::vector<std::string> runtime_library_candidates(const std::string& exe_dir, const std::string& name) {
  return {exe_dir + "/" + name, exe_dir + "/../lib/motiongpt/" + name};
}

}  // namespace mg
