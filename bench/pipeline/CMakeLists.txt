# A `pipeline run` with nothing to do over a HumanML3D-size synthetic dataset: the time
# the stage stamps cost, against another motiongpt binary (--baseline) in the same run.
add_executable(bench_noop_pipeline bench_noop_pipeline.cpp)
target_link_libraries(bench_noop_pipeline PRIVATE mg_warnings)
target_include_directories(bench_noop_pipeline PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(bench_noop_pipeline PRIVATE MG_MOTIONGPT_BIN="$<TARGET_FILE:motiongpt>")
add_dependencies(bench_noop_pipeline motiongpt)
