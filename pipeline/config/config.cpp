#include "pipeline/config/config.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "pipeline/config/bindings.h"
#include "pipeline/config/config_yaml.h"

namespace mg {

std::string Config::in_work_dir(const std::string& path) const {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(run.work_dir) / path).lexically_normal().string();
}

Config parse_config(const std::string& yaml_text, const std::string& source,
                    const std::vector<std::string>& overrides) {
  YAML::Node root = config::parse_config_yaml(yaml_text, source);
  for (const auto& o : overrides) config::apply_override(root, o);
  Config c;
  try {
    auto b = config::Binder::loader(root);
    config::bind(b, c);
    b.finish();
  } catch (Error& e) {
    if (e.file_path().empty()) e.file(source);
    throw;
  }
  c.source = source;
  return c;
}

Config load_config(const std::string& file, const std::vector<std::string>& overrides) {
  if (file.empty()) return parse_config(embedded_demo_config(), "<embedded demo>", overrides);
  return parse_config(read_file(file), file, overrides);
}

std::string dump_config(const Config& c, const std::string& section) {
  Config copy = c;
  YAML::Emitter out;
  out << YAML::BeginMap;
  auto b = config::Binder::dumper(out);
  config::bind(b, copy);
  out << YAML::EndMap;
  std::string text = std::string(out.c_str()) + "\n";
  if (section.empty()) return text;
  YAML::Node root = YAML::Load(text);
  if (!root[section]) throw bad_input("no config section '" + section + "'");
  YAML::Emitter one;
  one << YAML::BeginMap << YAML::Key << section << YAML::Value << root[section] << YAML::EndMap;
  return std::string(one.c_str()) + "\n";
}

}  // namespace mg
