# Process-wide runtime for the project's executables: the caching CPU allocator and the
# OpenMP wait-policy default (omp_defaults/, a separate library the launcher can link
# without libtorch).
mg_component(trainer_runtime DEPS ${TORCH_LIBRARIES} mg_omp_defaults)
add_subdirectory(omp_defaults)

# Executables that link libtorch directly (benchmarks): main() calls start_runtime(argv)
# first (start_runtime.h).
function(mg_link_runtime target)
  target_link_libraries(${target} PRIVATE mg_trainer_runtime mg_omp_defaults)
endfunction()
