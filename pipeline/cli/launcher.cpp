// `motiongpt`: a launcher without libtorch. It settles the process environment that
// libgomp reads when it is loaded (trainer/runtime/omp_defaults/omp_defaults.h says why),
// then loads the program proper, libmotiongpt_cli.so next to this executable, and runs it.
#include <dlfcn.h>
#include <limits.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "trainer/runtime/omp_defaults/omp_defaults.h"

int main(int argc, char** argv) {
  mg::set_omp_defaults();
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    std::fprintf(stderr, "motiongpt: cannot resolve /proc/self/exe\n");
    return 1;
  }
  std::string dir(self, size_t(n));
  dir.erase(dir.rfind('/'));
  const std::string lib = dir + "/libmotiongpt_cli.so";
  void* h = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    std::fprintf(stderr, "motiongpt: cannot load %s: %s\n", lib.c_str(), dlerror());
    return 1;
  }
  using entry_fn = int (*)(int, char**);
  const auto entry = reinterpret_cast<entry_fn>(dlsym(h, "motiongpt_main"));
  if (!entry) {
    std::fprintf(stderr, "motiongpt: %s has no motiongpt_main\n", lib.c_str());
    return 1;
  }
  return entry(argc, argv);
}
