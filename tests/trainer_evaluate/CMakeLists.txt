mg_test(test_trainer_evaluate LABELS unit DEPS mg_trainer_evaluate mg_dataprep_npy)
mg_use_torch(test_trainer_evaluate)

# ShardedAnswers under a real `mpirun -np 2` and `-np 3`.
mg_mpi_test(test_trainer_evaluate_mpi PREFIX trainer_evaluate.sharded_answers
            SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi/sharded_answers.cpp DEPS mg_trainer_evaluate)
