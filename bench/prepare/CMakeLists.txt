# End-to-end `prepare` time on a HumanML3D-size synthetic dataset (29k clips), with the
# extraction rate, against baselines measured in the same invocation (one thread; a
# plain fwrite of the same feature bytes for the write phase).
add_executable(bench_prepare bench_prepare.cpp)
target_link_libraries(bench_prepare PRIVATE mg_dataprep_prepare mg_warnings)
