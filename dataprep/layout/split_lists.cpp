#include "dataprep/layout/split_lists.h"

#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/strings.h"
#include "dataprep/layout/file_probe.h"

namespace mg {

const std::vector<std::string>& split_names() {
  static const std::vector<std::string> names{"train", "val", "test"};
  return names;
}

std::vector<std::string> read_id_list(const std::string& path) {
  const std::string text = read_file(path);
  std::vector<std::string> ids;
  std::set<std::string> seen;
  int64_t line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string id = trim(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (id.empty()) continue;
    if (id.find_first_of(" \t/#") != std::string::npos)
      throw bad_input("'" + id + "' is not a clip id (one id per line, no blanks, '/' or '#')")
          .file(path).row(line_no);
    if (!seen.insert(id).second)
      throw bad_input("id '" + id + "' is listed twice").file(path).row(line_no);
    ids.push_back(id);
  }
  return ids;
}

std::map<std::string, std::vector<std::string>> read_split_lists(const std::string& root) {
  std::map<std::string, std::vector<std::string>> splits;
  std::map<std::string, std::string> owner;  // id -> split that lists it
  for (const std::string& name : split_names()) {
    const std::string path = root + "/" + name + ".txt";
    if (probe_file(path).state == FilePresence::Missing)
      throw bad_input("missing split list").file(path)
          .hint("a HumanML3D / KIT-ML root holds train.txt, val.txt and test.txt");
    splits[name] = read_id_list(path);
    for (const std::string& id : splits[name]) {
      auto [it, fresh] = owner.emplace(id, name);
      if (!fresh)
        throw bad_input("id '" + id + "' is in both " + it->second + ".txt and " + name + ".txt")
            .file(path).hint("the split lists must be disjoint");
    }
  }
  return splits;
}

}  // namespace mg
