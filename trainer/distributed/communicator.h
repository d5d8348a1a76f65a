#pragma once
// Communication between the ranks of a data-parallel job, behind one small interface so
// that model and training code never include <mpi.h> (Horovod's Controller, llm.c's
// zero.cuh). Two implementations: MpiCommunicator (one process per device under mpirun)
// and SingleProcessCommunicator (-np 1 and tests), where every collective is the
// identity.
//
// Contract for every collective: all ranks call it in the same order with the same
// sizes; it blocks until the result is available on this rank. Buffers are plain host
// memory owned by the caller; nothing is allocated in the call. A failure of the
// transport (a dead peer) aborts the whole job — it never returns an error to resume.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace mg {

class Communicator {
 public:
  virtual ~Communicator() = default;

  virtual int rank() const = 0;   // 0 .. size()-1
  virtual int size() const = 0;   // world size W
  // Rank among the processes on this node, and their count (picks the GPU, and the
  // share of the node's cores for each rank's threads).
  virtual int local_rank() const = 0;
  virtual int local_size() const = 0;
  bool is_root() const { return rank() == 0; }

  // In place: data[i] = sum over ranks of data[i].
  virtual void allreduce_sum(float* data, size_t count) = 0;
  virtual void allreduce_sum(double* data, size_t count) = 0;
  // In place: the maximum over ranks (used to agree on a stop request or an error code).
  virtual void allreduce_max(int64_t* data, size_t count) = 0;
  // Copies `bytes` from `root`'s buffer into every rank's buffer.
  virtual void broadcast(void* data, size_t bytes, int root) = 0;
  virtual void barrier() = 0;
  // Ends every process of the job with `code` (never returns).
  [[noreturn]] virtual void abort(int code) = 0;

  // "single" or "mpi", for logs.
  virtual std::string kind() const = 0;
};

// True when this process was started by an MPI launcher (mpirun/srun set PMI or OMPI
// variables), i.e. when make_communicator() would give an MPI communicator.
bool launched_by_mpi();
// This process's rank as the launcher's environment gives it (0 when not launched by
// MPI): known before MPI is initialised, e.g. to let rank 0 alone take the work-dir lock.
int launcher_rank();

// The MPI communicator when launched_by_mpi(), else a single-process one. The returned
// object owns the MPI session: MPI is initialised on the first call and finalised when
// the last communicator is destroyed.
std::unique_ptr<Communicator> make_communicator();

// Broadcast helpers over broadcast(): the string/int64 of `root` on every rank.
void broadcast_string(Communicator& comm, std::string& s, int root = 0);
void broadcast_int64(Communicator& comm, int64_t& v, int root = 0);

}  // namespace mg
