# Data-parallel scaling of `motiongpt finetune`: 1 rank x 1 thread vs 2 ranks x 1 thread.
add_executable(bench_finetune ${CMAKE_CURRENT_SOURCE_DIR}/bench_finetune.cpp)
target_link_libraries(bench_finetune PRIVATE mg_trainer_llama mg_dataprep_h5 mg_core mg_warnings)
target_compile_definitions(bench_finetune PRIVATE MOTIONGPT_BIN="$<TARGET_FILE:motiongpt>"
                           MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(bench_finetune motiongpt)
