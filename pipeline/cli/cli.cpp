#include "pipeline/cli/cli.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <map>

#include "core/error.h"
#include "core/log.h"
#include "pipeline/cli/blas_check.h"
#include "pipeline/config/binder.h"
#include "pipeline/stages/runner.h"
#include "pipeline/stages/stage.h"

namespace mg {
namespace {

void print_main_help() {
  std::cout <<
      "motiongpt — MotionGPT (LLaMA + LoRA motion generation) in C++\n\n"
      "Usage:\n"
      "  motiongpt pipeline run [FILE] [--from STAGE] [--to STAGE] [--force] [--set k=v ...]\n"
      "      run the stale pipeline stages of FILE (default: the embedded demo config)\n"
      "  motiongpt config show [FILE] [--set k=v ...] [--section NAME]\n"
      "  motiongpt <stage> --config FILE [--set a.b=value ...] [stage flags]\n"
      "  motiongpt <stage> --help\n\nPipeline stages, in order:\n";
  for (const auto& s : all_stages())
    if (s.in_pipeline) std::printf("  %-16s %s\n", s.name.c_str(), s.summary.c_str());
  std::cout << "\nCommands:\n";
  for (const auto& s : all_stages())
    if (!s.in_pipeline) std::printf("  %-16s %s\n", s.name.c_str(), s.summary.c_str());
  std::cout << "\nExit codes: 0 success, 2 bad input or config, 1 internal error.\n";
}

void print_stage_help(const Stage& s) {
  std::cout << "motiongpt " << s.name << " — " << s.summary << "\n\nUsage: motiongpt "
            << s.name << (s.needs_config ? " --config FILE [--set a.b=value ...]" : "")
            << " [flags]\n";
  if (!s.usage.empty()) std::cout << "\n" << s.usage << "\n";
  if (s.needs_config)
    std::cout << "\n  --config FILE        YAML config (omit for the embedded demo config)\n"
                 "  --set a.b=value      override one config value (repeatable)\n";
  for (const auto& f : s.flags) {
    std::string left = "--" + f.name + (f.takes_value ? " VALUE" : "");
    std::printf("  %-20s %s%s\n", left.c_str(), f.help.c_str(),
                f.default_value.empty() ? "" : (" (default " + f.default_value + ")").c_str());
  }
}

struct Parsed {
  std::string config_file;
  bool has_config = false;
  std::vector<std::string> overrides;
  std::map<std::string, std::string> flags;
  std::vector<std::string> positional;
  bool help = false;
};

// Parses `args` against the common options and `flags`; unknown flags are errors.
Parsed parse_args(const std::vector<std::string>& args, const std::vector<StageFlag>& flags,
                  const std::string& command) {
  Parsed p;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto need_value = [&](const std::string& name) -> std::string {
      if (i + 1 >= args.size()) throw bad_input("missing value after " + name).field(command);
      return args[++i];
    };
    if (a == "--help" || a == "-h") { p.help = true; continue; }
    if (a == "--config") { p.config_file = need_value(a); p.has_config = true; continue; }
    if (a == "--set") { p.overrides.push_back(need_value(a)); continue; }
    if (a.rfind("--set=", 0) == 0) { p.overrides.push_back(a.substr(6)); continue; }
    if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), value;
      auto eq = name.find('=');
      bool inline_value = eq != std::string::npos;
      if (inline_value) { value = name.substr(eq + 1); name = name.substr(0, eq); }
      const StageFlag* flag = nullptr;
      for (const auto& f : flags)
        if (f.name == name) flag = &f;
      if (!flag) {
        std::vector<std::string> names = {"config", "set", "help"};
        for (const auto& f : flags) names.push_back(f.name);
        Error e = bad_input("unknown flag --" + name);
        e.field(command);
        std::string near = config::closest(name, names);
        if (!near.empty()) e.hint("did you mean --" + near + "?");
        throw e;
      }
      if (flag->takes_value && !inline_value) value = need_value(a);
      if (!flag->takes_value && !inline_value) value = "true";
      p.flags[name] = value;
      continue;
    }
    p.positional.push_back(a);
  }
  return p;
}

int run_stage(const Stage& stage, const std::vector<std::string>& rest) {
  Parsed p = parse_args(rest, stage.flags, stage.name);
  if (p.help) { print_stage_help(stage); return 0; }
  Config config;
  if (stage.needs_config) config = load_config(p.config_file, p.overrides);
  init_logging(-1, config.run.log_level);
  StageArgs args(p.flags, stage.flags);
  args.set_positional(p.positional);
  return run_stage_command(stage, config, args);
}

int dispatch(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_main_help();
    return args.empty() ? 2 : 0;
  }
  const std::string& cmd = args[0];
  std::vector<std::string> rest(args.begin() + 1, args.end());
  if (cmd == "config") {
    if (rest.empty() || rest[0] != "show")
      throw bad_input("expected `motiongpt config show [FILE]`").field("config");
    std::vector<std::string> tail(rest.begin() + 1, rest.end());
    const Stage* show = find_stage("config-show");
    Parsed p = parse_args(tail, show->flags, "config show");
    if (p.help) { print_stage_help(*show); return 0; }
    if (p.positional.size() > 1) throw bad_input("config show takes one FILE");
    std::string file = p.has_config ? p.config_file : (p.positional.empty() ? "" : p.positional[0]);
    Config c = load_config(file, p.overrides);
    return show->run(c, StageArgs(p.flags, show->flags));
  }
  if (cmd == "pipeline") {
    if (rest.empty() || rest[0] != "run")
      throw bad_input("expected `motiongpt pipeline run [FILE]`").field("pipeline");
    std::vector<std::string> tail(rest.begin() + 1, rest.end());
    std::vector<StageFlag> flags = {{"from", "first stage to run", true, ""},
                                    {"to", "last stage to run", true, ""},
                                    {"force", "run stages even when up to date", false, ""}};
    Parsed p = parse_args(tail, flags, "pipeline run");
    if (p.help) {
      std::cout << "Usage: motiongpt pipeline run [FILE] [--from STAGE] [--to STAGE] [--force]"
                   " [--set a.b=value ...]\n\nRuns the pipeline stages in order; a stage whose"
                   " outputs exist and whose config sections\nand input hashes are unchanged"
                   " is skipped. FILE defaults to the embedded demo config.\n";
      return 0;
    }
    if (p.positional.size() > 1) throw bad_input("pipeline run takes one FILE");
    std::string file = p.has_config ? p.config_file : (p.positional.empty() ? "" : p.positional[0]);
    Config c = load_config(file, p.overrides);
    init_logging(-1, c.run.log_level);
    warn_if_reference_blas();
    PipelineRange range;
    range.from = p.flags.count("from") ? p.flags["from"] : "";
    range.to = p.flags.count("to") ? p.flags["to"] : "";
    range.force = p.flags.count("force") > 0;
    return run_pipeline(c, range);
  }
  const Stage* stage = find_stage(cmd);
  if (!stage) {
    std::vector<std::string> names = {"pipeline", "config"};
    for (const auto& s : all_stages()) names.push_back(s.name);
    Error e = bad_input("unknown command '" + cmd + "'");
    std::string near = config::closest(cmd, names);
    e.hint(near.empty() ? "run `motiongpt --help`" : "did you mean '" + near + "'?");
    throw e;
  }
  return run_stage(*stage, rest);
}

}  // namespace

int run_cli(const std::vector<std::string>& args) {
  try {
    return dispatch(args);
  } catch (const Error& e) {
    std::fprintf(stderr, "motiongpt: error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motiongpt: internal error: %s\n", e.what());
    return 1;
  }
}

}  // namespace mg
