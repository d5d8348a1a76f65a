#pragma once
// What this build is: the project version, the git commit it was configured from, and
// the libtorch it links. Torch-free (the values are filled in by CMake at configure time,
// core/build_info.cpp.in), so every library can stamp its outputs with it.
#include <string>

namespace mg {

struct BuildInfo {
  std::string version;        // the CMake project VERSION, "0.1.0"
  std::string git_commit;     // short hash, "-dirty" appended for uncommitted changes;
                              // "unknown" when not built from a git checkout
  std::string torch_version;  // libtorch's CMake package version, "1.13.0"
  bool torch_cuda = false;    // whether that libtorch build has CUDA
};

const BuildInfo& build_info();

// One line naming all of the above, the same everywhere it appears (`motiongpt
// --version`, HDF5 root attribute `motiongpt_version`, trainer_state.json, reports,
// sample.json): "motiongpt 0.1.0 (git 74cfe55, libtorch 1.13.0, CPU)".
const std::string& build_version();

}  // namespace mg
