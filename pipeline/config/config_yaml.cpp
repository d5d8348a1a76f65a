#include "pipeline/config/config_yaml.h"

#include <cstdio>
#include <functional>
#include <map>

#include "core/error.h"
#include "core/utf8.h"

namespace mg::config {
namespace {

std::string line_of(const YAML::Node& n) { return std::to_string(n.Mark().line + 1); }

// Calls `visit(node, path)` for every key and value of the tree, depth first, with the
// key path of the value it belongs to ("finetune.steps", "generate.tasks[1]").
void walk(const YAML::Node& node, const std::string& path,
          const std::function<void(const YAML::Node&, const std::string&)>& visit) {
  visit(node, path);
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const std::string child = path.empty() ? key : path + "." + key;
      visit(kv.first, child);
      walk(kv.second, child, visit);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) walk(node[i], path + "[" + std::to_string(i) + "]", visit);
  }
}

void check_no_duplicate_keys(const YAML::Node& root, const std::string& source) {
  walk(root, "", [&](const YAML::Node& node, const std::string& path) {
    if (!node.IsMap()) return;
    std::map<std::string, YAML::Node> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) continue;
      const std::string& key = kv.first.Scalar();
      auto [it, fresh] = seen.emplace(key, kv.first);
      if (fresh) continue;
      const bool section = kv.second.IsMap();
      throw bad_input(std::string(section ? "section" : "key") + " given twice (lines " + line_of(it->second) +
                      " and " + line_of(kv.first) + ")")
          .file(source).field(path.empty() ? key : path + "." + key)
          .hint(section ? "merge the two sections into one" : "keep one of them");
    }
  });
}

// Bytes that are not UTF-8 are refused: yaml-cpp passes them through, and they would
// reach HDF5 attributes and JSON files that no reader can decode.
void check_utf8(const std::string& text, const std::string& source) {
  const size_t bad = first_invalid_utf8(text);
  if (bad == std::string::npos) return;
  size_t line = 1, col = 1;
  for (size_t i = 0; i < bad; ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02x", unsigned(static_cast<unsigned char>(text[bad])));
  Error e = bad_input("byte " + std::string(byte) + " at line " + std::to_string(line) + ", column " +
                      std::to_string(col) + " is not UTF-8");
  e.file(source).hint("save the file as UTF-8");
  try {  // name the key whose text holds it, when the text parses
    std::string key;
    walk(YAML::Load(text), "", [&](const YAML::Node& n, const std::string& path) {
      if (key.empty() && n.IsScalar() && first_invalid_utf8(n.Scalar()) != std::string::npos) key = path;
    });
    if (!key.empty()) e.field(key);
  } catch (const YAML::Exception&) {
  }
  throw e;
}

}  // namespace

YAML::Node parse_config_yaml(const std::string& text, const std::string& source) {
  check_utf8(text, source);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw bad_input("invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg).file(source);
  }
  if (docs.size() > 1) {
    const int line = docs[1].Mark().line;
    throw bad_input("a second YAML document" + (line >= 0 ? " at line " + std::to_string(line + 1) : std::string()) +
                    " ('---')")
        .file(source).hint("a config is one document: remove the '---' and merge the sections");
  }
  if (docs.empty() || docs[0].IsNull())
    throw bad_input("the config is empty").file(source).hint("a config is a YAML mapping of sections, e.g. `run:`");
  check_no_duplicate_keys(docs[0], source);
  return docs[0];
}

}  // namespace mg::config
