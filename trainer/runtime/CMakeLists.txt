# Process-wide runtime for the project's executables: the caching CPU allocator
# (installed by main) and the OpenMP wait-policy default (omp_defaults/).
mg_component(trainer_runtime DEPS ${TORCH_LIBRARIES})
add_subdirectory(omp_defaults)

# Every executable that trains or generates: links the allocator, then libgomp and
# mg_omp_defaults in that order and unconditionally, so that the loader runs
# mg_omp_defaults' constructor before libgomp's.
function(mg_link_runtime target)
  target_link_libraries(${target} PRIVATE mg_trainer_runtime -Wl,--no-as-needed ${MG_GOMP_LIB}
                        mg_omp_defaults -Wl,--as-needed)
endfunction()
