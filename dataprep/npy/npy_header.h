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

// The dtype check read_npy_real makes, for readers of .npy data held elsewhere (npz.h).
void require_real(const NpyHeader& h, const std::string& label, const std::string& what);
// The header's data block at `data` (numeric dtypes) converted to double, `out` holding
// the shape's element count.
void decode_values(const NpyHeader& h, const char* data, double* out);

}  // namespace mg::npy_detail
