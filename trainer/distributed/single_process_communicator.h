#pragma once
// The communicator of a job with one process: rank 0 of 1, every collective is the
// identity. Used for `-np 1` runs without a launcher and by unit tests.
#include "trainer/distributed/communicator.h"

namespace mg {

class SingleProcessCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  int local_rank() const override { return 0; }
  int local_size() const override { return 1; }
  void allreduce_sum(float*, size_t) override {}
  void allreduce_sum(double*, size_t) override {}
  void allreduce_max(int64_t*, size_t) override {}
  void broadcast(void*, size_t, int) override {}
  void barrier() override {}
  [[noreturn]] void abort(int code) override;
  std::string kind() const override { return "single"; }
};

}  // namespace mg
