#include "tests/common/mpi_test_main.h"

#include <gtest/gtest.h>

#include <memory>

namespace mg::test {
namespace {
Communicator* g_world = nullptr;
}  // namespace

Communicator& world() { return *g_world; }

}  // namespace mg::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  std::unique_ptr<mg::Communicator> comm = mg::make_communicator();
  mg::test::g_world = comm.get();
  int64_t worst = RUN_ALL_TESTS();
  comm->allreduce_max(&worst, 1);
  return worst == 0 ? 0 : 1;
}
