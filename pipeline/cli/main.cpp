#include "pipeline/cli/cli.h"

int main(int argc, char** argv) {
  return mg::run_cli(std::vector<std::string>(argv + 1, argv + argc));
}
