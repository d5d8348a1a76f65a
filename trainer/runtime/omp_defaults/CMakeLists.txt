# A constructor-only shared library; see omp_defaults.c for why it must be a shared
# library linked after libgomp.
add_library(mg_omp_defaults SHARED ${CMAKE_CURRENT_SOURCE_DIR}/omp_defaults.c)
find_library(MG_GOMP_LIB NAMES gomp libgomp.so.1 REQUIRED)
