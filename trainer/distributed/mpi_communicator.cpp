#include "trainer/distributed/mpi_communicator.h"

// We link the C library only (MPI::MPI_C): keep <mpi.h> from declaring the deprecated
// C++ bindings, which would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdlib>

#include "core/error.h"

namespace mg {

struct MpiCommunicator::State {
  MPI_Comm comm = MPI_COMM_NULL;
};

namespace {

void check(int rc, const char* what) {
  // With MPI_ERRORS_ARE_FATAL this is only reached for argument errors of our own.
  if (rc != MPI_SUCCESS) throw internal_error(std::string("MPI call failed: ") + what);
}

// MPI counts are int: large buffers go in chunks of at most INT_MAX elements.
template <class F>
void in_chunks(size_t count, F&& call) {
  const size_t step = size_t(INT_MAX);
  for (size_t done = 0; done < count; done += step) call(done, int(std::min(step, count - done)));
}

}  // namespace

MpiCommunicator::MpiCommunicator() : state_(std::make_unique<State>()) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    owns_init_ = true;
  }
  check(MPI_Comm_dup(MPI_COMM_WORLD, &state_->comm), "MPI_Comm_dup");
  // The default, stated explicitly: an error in any collective (a peer died) aborts.
  MPI_Comm_set_errhandler(state_->comm, MPI_ERRORS_ARE_FATAL);
  MPI_Comm_rank(state_->comm, &rank_);
  MPI_Comm_size(state_->comm, &size_);
  // The processes sharing this node's memory: their rank order picks GPUs and threads.
  MPI_Comm node = MPI_COMM_NULL;
  check(MPI_Comm_split_type(state_->comm, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node),
        "MPI_Comm_split_type");
  MPI_Comm_rank(node, &local_rank_);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
}

MpiCommunicator::~MpiCommunicator() {
  if (state_->comm != MPI_COMM_NULL) MPI_Comm_free(&state_->comm);
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (owns_init_ && !finalized) MPI_Finalize();
}

void MpiCommunicator::allreduce_sum(float* data, size_t count) {
  in_chunks(count, [&](size_t off, int n) {
    check(MPI_Allreduce(MPI_IN_PLACE, data + off, n, MPI_FLOAT, MPI_SUM, state_->comm),
          "MPI_Allreduce(float)");
  });
}

void MpiCommunicator::allreduce_sum(double* data, size_t count) {
  in_chunks(count, [&](size_t off, int n) {
    check(MPI_Allreduce(MPI_IN_PLACE, data + off, n, MPI_DOUBLE, MPI_SUM, state_->comm),
          "MPI_Allreduce(double)");
  });
}

void MpiCommunicator::allreduce_max(int64_t* data, size_t count) {
  in_chunks(count, [&](size_t off, int n) {
    check(MPI_Allreduce(MPI_IN_PLACE, data + off, n, MPI_INT64_T, MPI_MAX, state_->comm),
          "MPI_Allreduce(max)");
  });
}

void MpiCommunicator::broadcast(void* data, size_t bytes, int root) {
  in_chunks(bytes, [&](size_t off, int n) {
    check(MPI_Bcast(static_cast<char*>(data) + off, n, MPI_BYTE, root, state_->comm), "MPI_Bcast");
  });
}

void MpiCommunicator::barrier() { check(MPI_Barrier(state_->comm), "MPI_Barrier"); }

void MpiCommunicator::abort(int code) {
  MPI_Abort(state_->comm, code);
  std::_Exit(code);  // MPI_Abort does not return; this satisfies [[noreturn]]
}

}  // namespace mg
