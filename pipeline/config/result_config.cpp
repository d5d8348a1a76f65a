#include "pipeline/config/result_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace mg {

namespace {

void flatten(const YAML::Node& node, const std::string& path, const std::vector<std::string>& excluded,
             std::string& out) {
  if (std::find(excluded.begin(), excluded.end(), path) != excluded.end()) return;
  if (node.IsMap()) {
    for (const auto& kv : node) flatten(kv.second, path + "." + kv.first.as<std::string>(), excluded, out);
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  out += path + ": " + e.c_str() + "\n";
}

}  // namespace

std::string result_config_text(const Config& c, const std::vector<std::string>& sections,
                               const std::vector<std::string>& excluded_keys) {
  std::string out;
  for (const auto& section : sections) {
    const YAML::Node root = YAML::Load(dump_config(c, section));
    flatten(root[section], section, excluded_keys, out);
  }
  return out;
}

}  // namespace mg
