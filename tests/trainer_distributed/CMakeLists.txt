# The single-process communicator as a unit test; the MPI one under a real
# `mpirun -np 2` (label mpi; CI runs as root, hence --allow-run-as-root).
mg_test(test_trainer_distributed LABELS unit DEPS mg_trainer_distributed
        SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_single_process.cpp)

mg_mpi_test(test_trainer_distributed_mpi PREFIX trainer_distributed.mpi_collectives
            SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_collectives.cpp)
