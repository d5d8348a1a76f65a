#pragma once
// The main() of the tests run under `mpirun -np W` (mg_mpi_test in tests/CMakeLists.txt):
// every rank runs the same GoogleTest cases on the launcher's world, and a failure on any
// rank fails every rank, so mpirun's status is decided by all.
#include "trainer/distributed/communicator.h"

namespace mg::test {

// The communicator of the job (MPI under a launcher), valid while the tests run.
Communicator& world();

}  // namespace mg::test
