// Run under `mpirun -np W` (W >= 2): every collective of MpiCommunicator against values
// derived by hand from the rank numbers. Each rank runs the same tests; the process
// fails if any expectation fails on it, and mpirun reports the failure.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/common/mpi_test_main.h"
#include "trainer/distributed/communicator.h"

namespace mg {
namespace {

TEST(MpiCommunicator, IsTheLaunchersWorld) {
  ASSERT_TRUE(launched_by_mpi());
  EXPECT_EQ(test::world().kind(), "mpi");
  EXPECT_GE(test::world().size(), 2);
  EXPECT_GE(test::world().rank(), 0);
  EXPECT_LT(test::world().rank(), test::world().size());
  // All ranks of a test run on one node.
  EXPECT_EQ(test::world().local_size(), test::world().size());
  EXPECT_EQ(test::world().local_rank(), test::world().rank());
}

TEST(MpiCommunicator, AllreduceSumFloat) {
  const int W = test::world().size(), r = test::world().rank();
  std::vector<float> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(r + 1) * float(i);
  test::world().allreduce_sum(v.data(), v.size());
  const float ranks_sum = float(W * (W + 1) / 2);  // sum of r + 1
  for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], ranks_sum * float(i)) << i;
}

TEST(MpiCommunicator, AllreduceSumDoubleAndMax) {
  const int W = test::world().size(), r = test::world().rank();
  double d[2] = {0.5 * r, 1.0};
  test::world().allreduce_sum(d, 2);
  EXPECT_DOUBLE_EQ(d[0], 0.5 * W * (W - 1) / 2);
  EXPECT_DOUBLE_EQ(d[1], double(W));
  int64_t m[2] = {int64_t(r) * 10, r == 1 ? int64_t(2) : int64_t(0)};
  test::world().allreduce_max(m, 2);
  EXPECT_EQ(m[0], int64_t(W - 1) * 10);
  EXPECT_EQ(m[1], 2);  // one rank's error code reaches all
}

TEST(MpiCommunicator, BroadcastFromRoot) {
  std::string s = test::world().is_root() ? "checkpoints/step-000100" : "";
  broadcast_string(test::world(), s);
  EXPECT_EQ(s, "checkpoints/step-000100");
  int64_t v = test::world().rank() == 1 ? 77 : -1;
  broadcast_int64(test::world(), v, 1);
  EXPECT_EQ(v, 77);
  test::world().barrier();
}

}  // namespace
}  // namespace mg
