// The entry point of libmotiongpt_cli.so, called by the launcher (launcher.cpp).
#include "pipeline/cli/cli.h"
#include "trainer/runtime/cpu_caching_allocator.h"

extern "C" __attribute__((visibility("default"))) int motiongpt_main(int argc, char** argv) {
  mg::install_cpu_caching_allocator();  // before the first tensor: see the header for why
  return mg::run_cli(std::vector<std::string>(argv + 1, argv + argc));
}
