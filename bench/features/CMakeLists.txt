# Extraction throughput: C++ FeatureExtractor on one thread against the NumPy baseline
# reference_extract.py (written from docs/motion-representation.md#extraction), measured in the same
# invocation.
add_executable(bench_features bench_features.cpp)
target_link_libraries(bench_features PRIVATE mg_dataprep_motion mg_dataprep_npy mg_warnings)
target_compile_definitions(bench_features PRIVATE
    MOTIONGPT_FIXTURES_DEFAULT="${MOTIONGPT_FIXTURES}"
    BENCH_REFERENCE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/reference_extract.py")
