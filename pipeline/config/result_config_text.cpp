#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

#include "core/error.h"
#include "pipeline/config/config.h"

namespace mg {

namespace {

void flatten(const YAML::Node& node, const std::string& path, const std::set<std::string>& excluded,
             std::set<std::string>& seen, std::string& out) {
  if (excluded.count(path)) {
    seen.insert(path);
    return;
  }
  if (node.IsMap()) {
    for (const auto& kv : node) flatten(kv.second, path + "." + kv.first.as<std::string>(), excluded, seen, out);
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  out += path + ": " + e.c_str() + "\n";
}

}  // namespace

std::string result_config_text(const Config& c, const std::vector<std::string>& sections,
                               const std::vector<std::string>& excluded_keys) {
  const std::set<std::string> excluded(excluded_keys.begin(), excluded_keys.end());
  std::set<std::string> seen;
  std::string out;
  for (const auto& entry : sections) {
    // A section ("instruct"), or one key of it ("instruct.key_answer").
    const std::string section = entry.substr(0, entry.find('.'));
    YAML::Node node = YAML::Load(dump_config(c, section))[section];
    for (size_t from = section.size(); from < entry.size();) {
      const size_t end = std::min(entry.find('.', from + 1), entry.size());
      const YAML::Node child = static_cast<const YAML::Node&>(node)[entry.substr(from + 1, end - from - 1)];
      if (!child) throw internal_error("config key '" + entry + "' does not exist");
      node.reset(child);  // rebinding: `node = child` would write into the tree
      from = end;
    }
    flatten(node, entry, excluded, seen, out);
  }
  for (const auto& key : excluded)
    if (!seen.count(key))
      throw internal_error("excluded config key '" + key + "' is not a key of the sections given");
  return out;
}

}  // namespace mg
