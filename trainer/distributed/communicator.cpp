#include "trainer/distributed/communicator.h"

#include <cstdlib>

#include "trainer/distributed/mpi_communicator.h"
#include "trainer/distributed/single_process_communicator.h"

namespace mg {

void SingleProcessCommunicator::abort(int code) { std::_Exit(code); }

bool launched_by_mpi() {
  // OpenMPI's mpirun, PMIx launchers (srun --mpi=pmix) and MPICH/Hydra each set one.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

int launcher_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* s = std::getenv(v)) return std::atoi(s);
  return 0;
}

std::unique_ptr<Communicator> make_communicator() {
  if (launched_by_mpi()) return std::make_unique<MpiCommunicator>();
  return std::make_unique<SingleProcessCommunicator>();
}

void broadcast_int64(Communicator& comm, int64_t& v, int root) { comm.broadcast(&v, sizeof v, root); }

void broadcast_string(Communicator& comm, std::string& s, int root) {
  int64_t n = int64_t(s.size());
  broadcast_int64(comm, n, root);
  s.resize(size_t(n));
  if (n > 0) comm.broadcast(&s[0], size_t(n), root);
}

}  // namespace mg
