# The single-process communicator as a unit test; the MPI one under a real
# `mpirun -np 2` (label mpi; CI runs as root, hence --allow-run-as-root).
mg_test(test_trainer_distributed LABELS unit DEPS mg_trainer_distributed
        SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_single_process.cpp)

add_executable(test_trainer_distributed_mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi_collectives_main.cpp)
target_link_libraries(test_trainer_distributed_mpi PRIVATE mg_trainer_distributed GTest::gtest mg_warnings)
add_test(NAME trainer_distributed.mpi_collectives_np2
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2
                 $<TARGET_FILE:test_trainer_distributed_mpi>)
add_test(NAME trainer_distributed.mpi_collectives_np3
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 3
                 $<TARGET_FILE:test_trainer_distributed_mpi>)
set_tests_properties(trainer_distributed.mpi_collectives_np2 trainer_distributed.mpi_collectives_np3
                     PROPERTIES LABELS mpi TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=1")
