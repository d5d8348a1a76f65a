mg_test(test_trainer_evaluate LABELS unit DEPS mg_trainer_evaluate mg_dataprep_npy)
mg_use_torch(test_trainer_evaluate)

# ShardedAnswers under a real `mpirun -np 2` and `-np 3` (label mpi), as in
# tests/trainer_distributed.
add_executable(test_trainer_evaluate_mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi/sharded_answers_main.cpp)
target_link_libraries(test_trainer_evaluate_mpi PRIVATE mg_trainer_evaluate GTest::gtest mg_warnings)
foreach(np 2 3)
  add_test(NAME trainer_evaluate.sharded_answers_np${np}
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np ${np}
                   $<TARGET_FILE:test_trainer_evaluate_mpi>)
  set_tests_properties(trainer_evaluate.sharded_answers_np${np}
                       PROPERTIES LABELS mpi TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
