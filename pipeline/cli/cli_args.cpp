#include "pipeline/cli/cli_args.h"

#include "core/error.h"
#include "pipeline/config/binder.h"

namespace mg {
namespace {

const std::vector<std::string> kCommonFlags = {"config", "set", "log-level", "help"};

Error unknown_flag(const std::string& name, const std::vector<StageFlag>& flags, const std::string& command) {
  std::vector<std::string> names = kCommonFlags;
  for (const auto& f : flags) names.push_back(f.name);
  Error e = bad_input("unknown flag --" + name);
  e.field(command);
  const std::string near = config::closest(name, names);
  e.hint(near.empty() ? "see `motiongpt " + command + " --help`" : "did you mean --" + near + "?");
  return e;
}

}  // namespace

CliArgs parse_cli_args(const std::vector<std::string>& args, const std::vector<StageFlag>& flags,
                       const std::string& command) {
  CliArgs p;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") { p.help = true; continue; }
    if (a.size() < 3 || a.rfind("--", 0) != 0) { p.positional.push_back(a); continue; }
    std::string name = a.substr(2), value;
    const size_t eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) { value = name.substr(eq + 1); name = name.substr(0, eq); }
    const StageFlag* flag = nullptr;
    for (const auto& f : flags)
      if (f.name == name) flag = &f;
    const bool common = name == "config" || name == "set" || name == "log-level";
    if (!flag && !common) throw unknown_flag(name, flags, command);
    const bool takes_value = common || flag->takes_value;
    if (takes_value && !inline_value) {
      if (i + 1 >= args.size()) throw bad_input("missing value after --" + name).field(command);
      value = args[++i];
    }
    if (!takes_value && inline_value) throw bad_input("--" + name + " takes no value").field(command);
    if (name == "config") {
      p.config_flags.push_back(value);
    } else if (name == "set") {
      p.overrides.push_back(value);
    } else if (name == "log-level") {
      if (!p.log_level.empty()) throw bad_input("--log-level given twice").field(command);
      p.log_level = value;
    } else {
      if (p.flags.count(name)) throw bad_input("--" + name + " given twice").field(command);
      p.flags[name] = takes_value ? value : "true";
    }
  }
  return p;
}

std::string config_file_of(const CliArgs& a, const std::string& command) {
  if (a.config_flags.size() > 1)
    throw bad_input("--config given twice: '" + a.config_flags[0] + "' and '" + a.config_flags[1] + "'")
        .field(command).hint("give one config file; change single values with --set a.b=value");
  if (a.positional.size() > 1)
    throw bad_input("unexpected argument '" + a.positional[1] + "' after the config file '" + a.positional[0] + "'")
        .field(command).hint("`motiongpt " + command + " [FILE] [--set a.b=value ...] [flags]`");
  if (a.positional.empty()) return a.config_flags.empty() ? "" : a.config_flags[0];
  if (!a.config_flags.empty() && a.config_flags[0] != a.positional[0])
    throw bad_input("two config files: --config '" + a.config_flags[0] + "' and '" + a.positional[0] + "'")
        .field(command).hint("give one of them");
  return a.positional[0];
}

void refuse_config_args(const CliArgs& a, const std::string& command) {
  const std::string hint = "`motiongpt " + command + "` takes only flags; see `motiongpt " + command + " --help`";
  if (!a.positional.empty()) throw bad_input("unexpected argument '" + a.positional[0] + "'").field(command).hint(hint);
  if (!a.config_flags.empty()) throw bad_input("takes no config file (--config)").field(command).hint(hint);
  if (!a.overrides.empty()) throw bad_input("takes no config overrides (--set)").field(command).hint(hint);
}

}  // namespace mg
