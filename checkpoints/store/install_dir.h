#pragma once
// The commit step of a checkpoint save: moving the finished `<name>.partial/` folder to
// its final name, also when a checkpoint of that name already exists.
#include <string>

namespace mg {

// Suffix of a directory set aside for deletion (replaced or pruned checkpoints).
constexpr const char* kStaleSuffix = ".stale";

// Renames `partial` to `final_dir` and fsyncs `root` (their parent). If `final_dir`
// exists, the two are swapped atomically with renameat2(RENAME_EXCHANGE) and the old
// one deleted; when that is unavailable (some network filesystems), or `try_exchange`
// is false, the old one is renamed to `<final_dir>.stale` first — a crash between the
// two renames then loses this step's checkpoint (older ones stay valid). Throws
// mg::Error (Internal) when a rename fails.
void install_checkpoint_dir(const std::string& partial, const std::string& final_dir,
                            const std::string& root, bool try_exchange = true);

}  // namespace mg
