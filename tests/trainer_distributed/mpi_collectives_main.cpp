// Run under `mpirun -np W` (W >= 2): every collective of MpiCommunicator against values
// derived by hand from the rank numbers. Each rank runs the same tests; the process
// fails if any expectation fails on it, and mpirun reports the failure.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "trainer/distributed/communicator.h"
#include "trainer/distributed/mpi_communicator.h"

namespace mg {
namespace {

Communicator* g_comm = nullptr;

TEST(MpiCommunicator, IsTheLaunchersWorld) {
  ASSERT_TRUE(launched_by_mpi());
  EXPECT_EQ(g_comm->kind(), "mpi");
  EXPECT_GE(g_comm->size(), 2);
  EXPECT_GE(g_comm->rank(), 0);
  EXPECT_LT(g_comm->rank(), g_comm->size());
  // All ranks of a test run on one node.
  EXPECT_EQ(g_comm->local_size(), g_comm->size());
  EXPECT_EQ(g_comm->local_rank(), g_comm->rank());
}

TEST(MpiCommunicator, AllreduceSumFloat) {
  const int W = g_comm->size(), r = g_comm->rank();
  std::vector<float> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(r + 1) * float(i);
  g_comm->allreduce_sum(v.data(), v.size());
  const float ranks_sum = float(W * (W + 1) / 2);  // sum of r + 1
  for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], ranks_sum * float(i)) << i;
}

TEST(MpiCommunicator, AllreduceSumDoubleAndMax) {
  const int W = g_comm->size(), r = g_comm->rank();
  double d[2] = {0.5 * r, 1.0};
  g_comm->allreduce_sum(d, 2);
  EXPECT_DOUBLE_EQ(d[0], 0.5 * W * (W - 1) / 2);
  EXPECT_DOUBLE_EQ(d[1], double(W));
  int64_t m[2] = {int64_t(r) * 10, r == 1 ? int64_t(2) : int64_t(0)};
  g_comm->allreduce_max(m, 2);
  EXPECT_EQ(m[0], int64_t(W - 1) * 10);
  EXPECT_EQ(m[1], 2);  // one rank's error code reaches all
}

TEST(MpiCommunicator, BroadcastFromRoot) {
  std::string s = g_comm->is_root() ? "checkpoints/step-000100" : "";
  broadcast_string(*g_comm, s);
  EXPECT_EQ(s, "checkpoints/step-000100");
  int64_t v = g_comm->rank() == 1 ? 77 : -1;
  broadcast_int64(*g_comm, v, 1);
  EXPECT_EQ(v, 77);
  g_comm->barrier();
}

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  auto comm = std::make_unique<mg::MpiCommunicator>();
  mg::g_comm = comm.get();
  int rc = RUN_ALL_TESTS();
  // A failure on any rank fails every rank, so mpirun's status is decided by all.
  int64_t worst = rc;
  comm->allreduce_max(&worst, 1);
  return int(worst);
}
