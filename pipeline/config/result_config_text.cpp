#include <algorithm>

#include "pipeline/config/bindings.h"

namespace mg {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  size_t pos = 0;
  for (size_t dot; (dot = key.find('.', pos)) != std::string::npos; pos = dot + 1)
    parts.push_back(key.substr(pos, dot - pos));
  parts.push_back(key.substr(pos));
  return parts;
}

// The mapping that holds the last part of `parts` (an invalid node when a part is
// missing). Const access: a missing key is never inserted.
YAML::Node parent_of(const YAML::Node& root, const std::vector<std::string>& parts) {
  YAML::Node cur = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const YAML::Node& here = cur;
    YAML::Node next = here[parts[i]];
    if (!next.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
  }
  return cur;
}

}  // namespace

std::string result_config_text(const Config& c, const std::vector<std::string>& sections,
                               const std::vector<std::string>& excluded_keys) {
  YAML::Node mine = YAML::Load(dump_config(c));
  const YAML::Node defaults = YAML::Load(dump_config(Config{}));
  for (const std::string& key : excluded_keys) {
    const std::vector<std::string> parts = split_key(key);
    if (parts.size() < 2 || std::find(sections.begin(), sections.end(), parts[0]) == sections.end())
      throw internal_error("excluded config key '" + key + "' is not inside the sections given");
    YAML::Node from = parent_of(defaults, parts), to = parent_of(mine, parts);
    const YAML::Node& const_from = from;
    const YAML::Node& const_to = to;
    if (!from.IsMap() || !to.IsMap() || !const_from[parts.back()] || !const_to[parts.back()])
      throw internal_error("excluded config key '" + key + "' is not a config key");
    to[parts.back()] = YAML::Clone(const_from[parts.back()]);
  }
  std::string text;
  for (const std::string& s : sections) {
    const YAML::Node& const_mine = mine;
    if (!const_mine[s]) throw internal_error("no config section '" + s + "'");
    YAML::Emitter one;
    one << YAML::BeginMap << YAML::Key << s << YAML::Value << const_mine[s] << YAML::EndMap;
    text += std::string(one.c_str()) + "\n";
  }
  return text;
}

}  // namespace mg
