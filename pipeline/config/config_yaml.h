#pragma once
// The YAML text of a config -> one YAML tree, refusing what yaml-cpp accepts silently:
// an empty file, a second document (`---`), a key or section given twice (yaml-cpp
// keeps both and the binder would read only one), and bytes that are not UTF-8.
#include <yaml-cpp/yaml.h>

#include <string>

namespace mg::config {

// Parses `text`; every problem is an mg::Error (exit 2) naming `source` and, where there
// is one, the key path and line.
YAML::Node parse_config_yaml(const std::string& text, const std::string& source);

}  // namespace mg::config
