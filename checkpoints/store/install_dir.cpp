// Installing a finished checkpoint directory under its final name (install_dir.h).
#include "checkpoints/store/install_dir.h"

#include <fcntl.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mg {
namespace fs = std::filesystem;
namespace {

void rename_or_throw(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw io_error("cannot rename " + from, to, errno);
}

}  // namespace

void install_checkpoint_dir(const std::string& partial, const std::string& final_dir,
                            const std::string& root, bool try_exchange) {
  std::error_code ec;
  if (!fs::exists(final_dir, ec)) {
    rename_or_throw(partial, final_dir);
  } else if (try_exchange && ::renameat2(AT_FDCWD, partial.c_str(), AT_FDCWD,
                                         final_dir.c_str(), RENAME_EXCHANGE) == 0) {
    fsync_path(root);
    fs::remove_all(partial, ec);  // now holds the replaced checkpoint
  } else {
    const std::string stale = final_dir + kStaleSuffix;
    fs::remove_all(stale, ec);
    rename_or_throw(final_dir, stale);
    rename_or_throw(partial, final_dir);
    fsync_path(root);
    fs::remove_all(stale, ec);
  }
  fsync_path(root);
}

}  // namespace mg
