// The single-process communicator: rank 0 of 1, every collective leaves data as it is,
// and make_communicator() picks it when no MPI launcher started the process.
#include <gtest/gtest.h>

#include <cstdlib>

#include "trainer/distributed/communicator.h"
#include "trainer/distributed/single_process_communicator.h"

namespace mg {

TEST(SingleProcessCommunicator, IsRankZeroOfOne) {
  SingleProcessCommunicator c;
  EXPECT_EQ(c.rank(), 0);
  EXPECT_EQ(c.size(), 1);
  EXPECT_EQ(c.local_rank(), 0);
  EXPECT_EQ(c.local_size(), 1);
  EXPECT_TRUE(c.is_root());
  EXPECT_EQ(c.kind(), "single");
}

TEST(SingleProcessCommunicator, CollectivesAreIdentity) {
  SingleProcessCommunicator c;
  float f[3] = {1.5f, -2.0f, 3.25f};
  c.allreduce_sum(f, 3);
  EXPECT_EQ(f[0], 1.5f);
  EXPECT_EQ(f[1], -2.0f);
  EXPECT_EQ(f[2], 3.25f);
  double d[2] = {0.1, 7.0};
  c.allreduce_sum(d, 2);
  EXPECT_EQ(d[0], 0.1);
  int64_t m[2] = {-4, 9};
  c.allreduce_max(m, 2);
  EXPECT_EQ(m[0], -4);
  EXPECT_EQ(m[1], 9);
  std::string s = "hello";
  broadcast_string(c, s);
  EXPECT_EQ(s, "hello");
  int64_t v = 42;
  broadcast_int64(c, v);
  EXPECT_EQ(v, 42);
  c.barrier();
}

TEST(MakeCommunicator, SingleWithoutLauncher) {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) ::unsetenv(v);
  EXPECT_FALSE(launched_by_mpi());
  auto c = make_communicator();
  EXPECT_EQ(c->kind(), "single");
  EXPECT_EQ(c->size(), 1);
}

}  // namespace mg
