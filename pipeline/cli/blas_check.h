#pragma once
// Which BLAS libtorch will use. Debian's reference BLAS makes matrix products ~14x
// slower than OpenBLAS, so start-up says so when it is the active libblas.so.3.
#include <string>

namespace mg {

// Real path of the libblas.so.3 loaded in this process ("" if none is loaded).
std::string active_blas_library();
// Logs a warning (with the fix) when the reference BLAS is active.
void warn_if_reference_blas();

}  // namespace mg
