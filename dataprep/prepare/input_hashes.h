#pragma once
// The sha256 of every input of `prepare`, stored in motions.h5 (attr inputs_sha256) so a
// reader can tell what the file was made from. Same rule as the stage runner's stamp: a
// file by its content; a folder (tens of thousands of clips) by its listing of relative
// name, size and modification time, prefixed "dir:"; an absent path as "missing".
#include <map>
#include <string>
#include <vector>

namespace mg {

std::string hash_input_path(const std::string& path);
std::map<std::string, std::string> hash_input_paths(const std::vector<std::string>& paths);

}  // namespace mg
