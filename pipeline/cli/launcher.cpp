// `motiongpt`: a launcher without libtorch. It settles what must be settled before
// libtorch is loaded — the environment libgomp reads when it is loaded (chosen by the verb
// it runs) and the handling of subnormal floats that the threads created later inherit
// (trainer/runtime/launch_defaults/ says why) — then loads the program proper,
// libmotiongpt_cli.so (core/install_layout.h says where it is), and runs it.
#include <dlfcn.h>
#include <limits.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/install_layout.h"
#include "trainer/runtime/launch_defaults/flush_denormals.h"
#include "trainer/runtime/launch_defaults/omp_defaults.h"

int main(int argc, char** argv) {
  mg::set_omp_defaults(mg::omp_work_of(argc > 1 ? argv[1] : ""));
  if (mg::flush_denormals() == mg::DenormalsSetting::bad_value) {
    // The message of every other bad setting (core/error.h), exit code 2 (kExitBadInput):
    // this launcher links nothing that defines them.
    std::fprintf(stderr, "motiongpt: error: MG_DENORMALS: '%s' is not a choice (hint: keep | flush, the default)\n",
                 std::getenv("MG_DENORMALS"));
    return 2;
  }
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    std::fprintf(stderr, "motiongpt: cannot resolve /proc/self/exe\n");
    return 1;
  }
  std::string dir(self, size_t(n));
  dir.erase(dir.rfind('/'));
  void* h = nullptr;
  std::string lib, tried;
  for (const auto& path : mg::runtime_library_candidates(dir, "libmotiongpt_cli.so")) {
    // A missing file is the expected miss of the other layout; any other failure is
    // a broken library and is reported as is.
    if (access(path.c_str(), F_OK) != 0) {
      tried += "\n  " + path + ": not found";
      continue;
    }
    lib = path;
    h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      std::fprintf(stderr, "motiongpt: cannot load %s: %s\n", path.c_str(), dlerror());
      return 1;
    }
    break;
  }
  if (!h) {
    std::fprintf(stderr, "motiongpt: libmotiongpt_cli.so not found; tried:%s\n", tried.c_str());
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
