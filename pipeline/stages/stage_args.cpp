#include "pipeline/stages/stage.h"

#include "core/error.h"

namespace mg {

std::string StageArgs::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  for (const auto& f : flags_)
    if (f.name == name) return f.default_value;
  throw internal_error("StageArgs::get of undeclared flag --" + name);
}

int64_t StageArgs::get_int(const std::string& name) const {
  const std::string v = get(name);
  size_t pos = 0;
  try {
    long long x = std::stoll(v, &pos);
    if (pos == v.size()) return x;
  } catch (...) {
  }
  throw bad_input("expected an integer, got '" + v + "'").field("--" + name);
}

std::vector<std::string> StageArgs::as_argv() const {
  std::vector<std::string> argv;
  for (const auto& [name, value] : values_) {
    argv.push_back("--" + name);
    for (const auto& f : flags_)
      if (f.name == name && f.takes_value) argv.push_back(value);
  }
  return argv;
}

}  // namespace mg
