#pragma once
// The hash of an input path, shared by the stage runner's stamps and the inputs_sha256
// attributes of the output files: a file by its content (sha256, through the process's
// FileDigestCache, so each file is read at most once); a folder (tens of thousands of
// clips) by its listing of relative name, size and modification time, prefixed "dir:";
// an absent path as "missing".
#include <map>
#include <string>
#include <vector>

namespace mg {

std::string hash_input_path(const std::string& path);
std::map<std::string, std::string> hash_input_paths(const std::vector<std::string>& paths);

}  // namespace mg
