# Process-wide runtime for the project's executables: the caching CPU allocator and the
# OpenMP wait-policy default (omp_defaults/, a separate library the launcher can link
# without libtorch).
mg_component(trainer_runtime DEPS ${TORCH_LIBRARIES})
add_subdirectory(omp_defaults)

# Executables that link libtorch directly (benchmarks): main() calls
# reexec_with_omp_defaults(argv) first, then install_cpu_caching_allocator().
function(mg_link_runtime target)
  target_link_libraries(${target} PRIVATE mg_trainer_runtime mg_omp_defaults)
endfunction()
