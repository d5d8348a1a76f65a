#pragma once
// Split lists of the HumanML3D / KIT-ML layout (docs/motion-representation.md#dataset-layout): `train.txt`,
// `val.txt`, `test.txt` in the dataset root, one id per line (LF; a CR before it and
// surrounding blanks are tolerated, blank lines skipped). `train_val.txt` and `all.txt`
// are unions of those three and are not read.
#include <map>
#include <string>
#include <vector>

namespace mg {

// The split names prepare reads, in the order they are stored.
const std::vector<std::string>& split_names();   // {"train", "val", "test"}

// Ids of one list file, in file order. Throws mg::Error (BadInput) naming the file and
// the line (row = 1-based line number) for an id with inner whitespace, '/', '#' or a
// duplicate; and for a missing/unreadable file.
std::vector<std::string> read_id_list(const std::string& path);

// train/val/test lists of `root`. Throws mg::Error naming the first missing list file,
// or both files when an id appears in two splits (they must be disjoint, check C-22 of
// docs/motion-representation.md#checks).
std::map<std::string, std::vector<std::string>> read_split_lists(const std::string& root);

}  // namespace mg
