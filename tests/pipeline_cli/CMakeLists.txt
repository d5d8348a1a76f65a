# The CLI as a user meets it (no libtorch in these tests), and `motiongpt merge`, whose
# test loads the merged model (libtorch, on the shared precompiled header).
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_srcs ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_merge.cpp)
mg_test(test_pipeline_cli LABELS integration DEPS mg_core mg_dataprep_h5 SOURCES ${cli_srcs})
add_dependencies(test_pipeline_cli motiongpt)
target_compile_definitions(test_pipeline_cli PRIVATE
    MG_TEST_PROJECT_VERSION="${PROJECT_VERSION}"
    MG_TEST_TORCH_VERSION="${MG_TORCH_VERSION}"
    MG_TEST_CMAKE="${CMAKE_COMMAND}"
    MG_TEST_BUILD_DIR="${CMAKE_BINARY_DIR}")

mg_test(test_pipeline_merge LABELS integration DEPS mg_trainer_llama
        SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_merge.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli_test_util.cpp)
add_dependencies(test_pipeline_merge motiongpt)
mg_use_torch(test_pipeline_merge)

# The lock tests' other run: a process that holds a work dir until it is killed.
add_executable(work_dir_lock_holder lock_holder/work_dir_lock_holder.cpp)
target_link_libraries(work_dir_lock_holder PRIVATE mg_core mg_warnings)
add_dependencies(test_pipeline_cli work_dir_lock_holder)
target_compile_definitions(test_pipeline_cli PRIVATE MG_LOCK_HOLDER="$<TARGET_FILE:work_dir_lock_holder>")
