#pragma once
// A caption side file for clips read from a folder (BVH files, AMASS-style .npz): one
// line per caption, "<clip id>#<caption>", optionally followed by "#<tokens>#<start>#<end>"
// as in HumanML3D texts; blank lines and lines starting with '//' are skipped. An id may
// have several lines.
#include <map>
#include <string>
#include <vector>

#include "dataprep/prepare/raw_clip.h"

namespace mg {

// Captions per clip id, in file order. Throws mg::Error naming the file and line for a
// line without '#', an empty id or caption, a bad start/end, or text that is not UTF-8.
std::map<std::string, std::vector<Caption>> read_caption_side_file(const std::string& path);

}  // namespace mg
