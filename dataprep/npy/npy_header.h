#pragma once
// Internal to dataprep/npy: parsing and formatting of the .npy header dictionary
// ("{'descr': '<f4', 'fortran_order': False, 'shape': (170, 263), }").
#include <string>

#include "dataprep/npy/npy.h"

namespace mg::npy_detail {

// Parses the whole file prefix (magic, version, header length, dictionary) from `bytes`
// and validates it against `file_size`. Throws mg::Error naming `path` and the field.
NpyHeader parse_header(const std::string& bytes, int64_t file_size, const std::string& path);

// The format-1.0 prefix for `dtype` and `shape`, padded with spaces and a final '\n' so
// that the data starts at a multiple of 64 bytes.
std::string format_header(const std::string& dtype, const std::vector<int64_t>& shape);

}  // namespace mg::npy_detail
