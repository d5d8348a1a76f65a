# AMASS sequences to joint positions: the C++ path of `prepare` (npz read + forward
# kinematics) against the NumPy reference of the tests (tests/dataprep_amass/
# amass_reference.py), measured in the same invocation.
add_executable(bench_amass bench_amass.cpp)
target_link_libraries(bench_amass PRIVATE mg_dataprep_amass mg_core mg_warnings)
target_compile_definitions(bench_amass PRIVATE
    MOTIONGPT_FIXTURES_DEFAULT="${MOTIONGPT_FIXTURES}"
    BENCH_REFERENCE_SCRIPT="${CMAKE_SOURCE_DIR}/tests/dataprep_amass/amass_reference.py")
