# What a process must settle before libtorch is loaded (the OpenMP wait policy, the
# handling of subnormal floats). No dependencies: the `motiongpt` launcher links it
# without libtorch (omp_defaults.h, flush_denormals.h).
add_library(mg_launch_defaults STATIC ${CMAKE_CURRENT_SOURCE_DIR}/omp_defaults.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/flush_denormals.cpp)
target_include_directories(mg_launch_defaults PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(mg_launch_defaults PRIVATE mg_warnings)
