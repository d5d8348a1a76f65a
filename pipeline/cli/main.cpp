#include "pipeline/cli/cli.h"
#include "trainer/runtime/cpu_caching_allocator.h"

int main(int argc, char** argv) {
  mg::install_cpu_caching_allocator();  // before the first tensor: see the header for why
  return mg::run_cli(std::vector<std::string>(argv + 1, argv + argc));
}
