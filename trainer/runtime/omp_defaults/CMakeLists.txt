# No dependencies: the `motiongpt` launcher links it without libtorch (omp_defaults.h).
add_library(mg_omp_defaults STATIC ${CMAKE_CURRENT_SOURCE_DIR}/omp_defaults.cpp)
target_include_directories(mg_omp_defaults PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(mg_omp_defaults PRIVATE mg_warnings)
