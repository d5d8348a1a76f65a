# Process-wide runtime for the project's executables: the caching CPU allocator, the
# OpenMP wait-policy and subnormal-float defaults (launch_defaults/, a separate library the launcher can link
# without libtorch) and the device picker every stage uses.
mg_component(trainer_runtime DEPS mg_core mg_launch_defaults ${CMAKE_DL_LIBS})
mg_use_torch(mg_trainer_runtime)
add_subdirectory(launch_defaults)

# Executables that link libtorch directly (benchmarks): main() calls start_runtime(argv)
# first (start_runtime.h).
function(mg_link_runtime target)
  target_link_libraries(${target} PRIVATE mg_trainer_runtime mg_launch_defaults)
endfunction()

# torch_draws.cpp passes 32-byte vectors between helpers of its own, compiled for AVX2 and
# for the baseline (target_clones): GCC's -Wpsabi note on that ABI does not apply inside
# one file. (A file with its own options compiles outside the unity batches.)
set_source_files_properties(torch_draws.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
