#pragma once
// `run:` — where a run lives and what it runs on.
#include <string>

namespace mg {

struct RunOptions {
  std::string name = "run";            // label in logs and reports
  std::string work_dir = "runs/run";   // every stage's outputs go under this folder
  int seed = 1234;                     // root of every random choice
  std::string device = "cpu";          // cpu | cuda
  int threads = 0;                     // intra-op threads per process; 0 = all cores / ranks
  std::string log_level = "info";      // trace | debug | info | warn | error
};

}  // namespace mg
