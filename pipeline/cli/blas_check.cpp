#include "pipeline/cli/blas_check.h"

#include <link.h>
#include <spdlog/spdlog.h>

#include <climits>
#include <cstdlib>
#include <cstring>

namespace mg {

std::string active_blas_library() {
  std::string found;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        const char* name = info->dlpi_name;
        if (name && std::strstr(name, "libblas.so")) {
          char real[PATH_MAX];
          *static_cast<std::string*>(data) = realpath(name, real) ? real : name;
          return 1;
        }
        return 0;
      },
      &found);
  return found;
}

void warn_if_reference_blas() {
  const std::string blas = active_blas_library();
  if (blas.empty() || blas.find("openblas") != std::string::npos) {
    spdlog::debug("BLAS: {}", blas.empty() ? "libtorch's own" : blas);
    return;
  }
  spdlog::warn(
      "BLAS: {} is the reference BLAS (about 14x slower matrix products). Install "
      "libopenblas0-pthread and select it: update-alternatives --set "
      "libblas.so.3-x86_64-linux-gnu /usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3",
      blas);
}

}  // namespace mg
