mg_test(test_pipeline_cli LABELS integration DEPS mg_core)
add_dependencies(test_pipeline_cli motiongpt)

# The lock tests' other run: a process that holds a work dir until it is killed.
add_executable(work_dir_lock_holder lock_holder/work_dir_lock_holder.cpp)
target_link_libraries(work_dir_lock_holder PRIVATE mg_core mg_warnings)
add_dependencies(test_pipeline_cli work_dir_lock_holder)
target_compile_definitions(test_pipeline_cli PRIVATE MG_LOCK_HOLDER="$<TARGET_FILE:work_dir_lock_holder>")
