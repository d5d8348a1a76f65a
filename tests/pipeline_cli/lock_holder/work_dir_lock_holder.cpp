// work_dir_lock_holder DIR: takes the work-dir lock of DIR, prints "held <pid>" and waits
// until it is killed: the other run of the lock tests, a process that is not an
// ancestor of the `motiongpt` they start.
#include <unistd.h>

#include <cstdio>

#include "core/error.h"
#include "core/work_dir_lock.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: work_dir_lock_holder DIR\n");
    return 2;
  }
  try {
    mg::WorkDirLock lock(argv[1], "test holder");
    std::printf("held %d\n", int(::getpid()));
    std::fflush(stdout);
    for (;;) ::pause();
  } catch (const mg::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return e.exit_code();
  }
}
