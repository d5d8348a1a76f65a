#pragma once
// The command line of one command, parsed against its flags. Common to every command:
//   FILE or --config FILE   the YAML config (at most one, and not two different ones)
//   --set a.b=value         a config override (repeatable)
//   --log-level LEVEL       overrides SPDLOG_LEVEL and run.log_level
//   --help, -h
// Nothing is ignored: an unknown flag, a flag given twice, a missing value or an
// unexpected argument is an mg::Error (exit 2) naming it.
#include <map>
#include <string>
#include <vector>

#include "pipeline/stages/stage.h"

namespace mg {

struct CliArgs {
  std::vector<std::string> config_flags;   // values of --config, in order
  std::vector<std::string> positional;
  std::vector<std::string> overrides;      // --set values, in order
  std::map<std::string, std::string> flags;
  std::string log_level;                   // "" when not given
  bool help = false;
};

// Parses `args` (the words after the command name) against `flags`.
CliArgs parse_cli_args(const std::vector<std::string>& args, const std::vector<StageFlag>& flags,
                       const std::string& command);

// The config FILE of a command that takes one: the positional FILE or --config FILE
// ("" when neither is given: the embedded demo config).
std::string config_file_of(const CliArgs& a, const std::string& command);

// For a command that takes no config: any positional, --config or --set is an error.
void refuse_config_args(const CliArgs& a, const std::string& command);

}  // namespace mg
