#pragma once
// Small string helpers shared by every library.
#include <string>
#include <vector>

namespace mg {

// `s` without leading and trailing ASCII whitespace (space, \t, \n, \v, \f, \r).
std::string trim(const std::string& s);
// The last component of a '/'-separated path ("runs/demo/motions.h5" -> "motions.h5").
std::string file_name_of(const std::string& path);
bool has_suffix(const std::string& s, const std::string& suffix);
// The parts of `s` between the separators: "a#b#" -> {"a", "b", ""}; "" -> {""}.
std::vector<std::string> split(const std::string& s, char sep);

}  // namespace mg
