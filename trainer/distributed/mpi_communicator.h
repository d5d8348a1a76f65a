#pragma once
// MPI implementation of Communicator. It works on its own duplicate of MPI_COMM_WORLD
// (so a library that also uses MPI cannot mix its messages with ours) and keeps the
// MPI_ERRORS_ARE_FATAL handler on it: a dead or unreachable rank aborts the whole job
// instead of leaving the others waiting in a collective. <mpi.h> stays in the .cpp.
#include <memory>

#include "trainer/distributed/communicator.h"

namespace mg {

class MpiCommunicator final : public Communicator {
 public:
  // Initialises MPI if nobody has yet (MPI_THREAD_FUNNELED: only the main thread
  // communicates), duplicates the world communicator.
  MpiCommunicator();
  // Frees the communicator and finalises MPI if this object initialised it.
  ~MpiCommunicator() override;
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int local_rank() const override { return local_rank_; }
  int local_size() const override { return local_size_; }
  void allreduce_sum(float* data, size_t count) override;
  void allreduce_sum(double* data, size_t count) override;
  void allreduce_max(int64_t* data, size_t count) override;
  void broadcast(void* data, size_t bytes, int root) override;
  void barrier() override;
  [[noreturn]] void abort(int code) override;
  std::string kind() const override { return "mpi"; }

 private:
  struct State;                  // holds the MPI_Comm; defined in the .cpp
  std::unique_ptr<State> state_;
  int rank_ = 0, size_ = 1, local_rank_ = 0, local_size_ = 1;
  bool owns_init_ = false;
};

}  // namespace mg
