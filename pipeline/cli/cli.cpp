#include "pipeline/cli/cli.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "core/build_info.h"
#include "core/error.h"
#include "core/log.h"
#include "pipeline/cli/blas_check.h"
#include "pipeline/cli/cli_args.h"
#include "pipeline/config/binder.h"
#include "pipeline/stages/runner.h"
#include "pipeline/stages/stage.h"

namespace mg {
namespace {

const std::string kExitCodesHelp =
    "Exit codes: " + std::to_string(kExitOk) + " success, " + std::to_string(kExitInternal) +
    " internal error (a bug: please report it), " + std::to_string(kExitBadInput) +
    " bad input or\nconfig (the message names the file and the field), " + std::to_string(kExitStopped) +
    " stopped by SIGTERM/SIGINT after\nsaving a checkpoint (run the same command again to resume).\n";

void print_main_help() {
  std::cout <<
      "motiongpt — MotionGPT (LLaMA + LoRA motion generation) in C++\n\n"
      "Usage:\n"
      "  motiongpt pipeline run [FILE] [--from STAGE] [--to STAGE] [--force] [--set k=v ...]\n"
      "      run the stale pipeline stages of FILE (default: the embedded demo config)\n"
      "  motiongpt config show [FILE] [--set k=v ...] [--section NAME]\n"
      "  motiongpt <stage> [FILE] [--set a.b=value ...] [stage flags]\n"
      "      FILE (or --config FILE) is the YAML config; omitted: the embedded demo config\n"
      "  motiongpt <stage> --help\n"
      "  motiongpt --version\n\n"
      "Every command takes --log-level trace|debug|info|warn|error (over SPDLOG_LEVEL, over\n"
      "run.log_level). Stages also append their log to <work_dir>/logs/<stage>.log.\n\n"
      "Pipeline stages, in order:\n";
  for (const auto& s : all_stages())
    if (s.in_pipeline) std::printf("  %-16s %s\n", s.name.c_str(), s.summary.c_str());
  std::cout << "\nCommands:\n";
  for (const auto& s : all_stages())
    if (!s.in_pipeline) std::printf("  %-16s %s\n", s.name.c_str(), s.summary.c_str());
  std::cout << "\n" << kExitCodesHelp;
}

void print_stage_help(const Stage& s) {
  std::cout << "motiongpt " << s.name << " — " << s.summary << "\n\nUsage: motiongpt " << s.name
            << (s.needs_config ? " [FILE] [--set a.b=value ...]" : "") << " [flags]\n";
  if (!s.usage.empty()) std::cout << "\n" << s.usage << "\n";
  std::cout << "\n";
  if (s.needs_config)
    std::cout << "  FILE, --config FILE  YAML config (omit for the embedded demo config)\n"
                 "  --set a.b=value      override one config value (repeatable)\n";
  std::cout << "  --log-level LEVEL    trace | debug | info | warn | error\n";
  for (const auto& f : s.flags) {
    std::string left = "--" + f.name + (f.takes_value ? " VALUE" : "");
    std::printf("  %-20s %s%s\n", left.c_str(), f.help.c_str(),
                f.default_value.empty() ? "" : (" (default " + f.default_value + ")").c_str());
  }
  std::cout << "\n" << kExitCodesHelp;
}

// Loads the config of a command that takes one, or refuses config arguments.
Config config_for(const CliArgs& a, bool needs_config, const std::string& command) {
  if (needs_config) return load_config(config_file_of(a, command), a.overrides);
  refuse_config_args(a, command);
  return Config();
}

// Logging at the resolved level (see resolve_log_level). The resolved level is also what
// the config records, and a --log-level reaches the processes this one starts (mpirun
// ranks read SPDLOG_LEVEL).
void start_logging(const CliArgs& a, Config& c) {
  c.run.log_level = resolve_log_level(a.log_level, c.run.log_level);
  if (!a.log_level.empty()) ::setenv("SPDLOG_LEVEL", a.log_level.c_str(), 1);
  init_logging(-1, c.run.log_level);
}

int run_command(const Stage& stage, const std::vector<std::string>& rest, const std::string& command) {
  CliArgs a = parse_cli_args(rest, stage.flags, command);
  if (a.help) { print_stage_help(stage); return 0; }
  Config config = config_for(a, stage.needs_config, command);
  start_logging(a, config);
  return run_stage_command(stage, config, StageArgs(a.flags, stage.flags));
}

int run_pipeline_command(const std::vector<std::string>& rest) {
  const std::vector<StageFlag> flags = {{"from", "first stage to run", true, ""},
                                        {"to", "last stage to run", true, ""},
                                        {"force", "run stages even when up to date", false, ""}};
  CliArgs a = parse_cli_args(rest, flags, "pipeline run");
  if (a.help) {
    std::cout << "Usage: motiongpt pipeline run [FILE] [--from STAGE] [--to STAGE] [--force]"
                 " [--set a.b=value ...]\n\nRuns the pipeline stages in order; a stage whose"
                 " outputs exist and whose config sections\nand input hashes are unchanged"
                 " is skipped. FILE (or --config FILE) defaults to the embedded demo\nconfig."
                 " The runner logs to <work_dir>/logs/pipeline.log, each stage to its own\n"
                 "<work_dir>/logs/<stage>.log.\n\n" << kExitCodesHelp;
    return 0;
  }
  Config c = config_for(a, true, "pipeline run");
  start_logging(a, c);
  set_log_file(c.in_work_dir("logs/pipeline.log"));
  warn_if_reference_blas();
  PipelineRange range;
  range.from = a.flags.count("from") ? a.flags["from"] : "";
  range.to = a.flags.count("to") ? a.flags["to"] : "";
  range.force = a.flags.count("force") > 0;
  return run_pipeline(c, range);
}

// `motiongpt [--log-level L] COMMAND ...`: a leading --log-level applies like one given
// after the command.
std::vector<std::string> hoist_log_level(const std::vector<std::string>& args) {
  std::vector<std::string> out = args;
  if (out.size() >= 2 && out[0] == "--log-level") {
    std::rotate(out.begin(), out.begin() + 2, out.end());
    if (out.size() == 2) throw bad_input("missing command after --log-level").hint("run `motiongpt --help`");
  } else if (!out.empty() && out[0].rfind("--log-level=", 0) == 0) {
    std::rotate(out.begin(), out.begin() + 1, out.end());
    if (out.size() == 1) throw bad_input("missing command after --log-level").hint("run `motiongpt --help`");
  }
  return out;
}

int dispatch(const std::vector<std::string>& raw) {
  if (raw.empty() || raw[0] == "--help" || raw[0] == "-h" || raw[0] == "help") {
    print_main_help();
    return raw.empty() ? kExitBadInput : kExitOk;
  }
  const std::vector<std::string> args = hoist_log_level(raw);
  if (args[0] == "--version") {
    if (args.size() > 1) throw bad_input("--version takes no other argument, got '" + args[1] + "'");
    std::cout << build_version() << "\n";
    return kExitOk;
  }
  const std::string& cmd = args[0];
  std::vector<std::string> rest(args.begin() + 1, args.end());
  auto sub = [&](const std::string& verb) {
    if (rest.empty() || rest[0] != verb)
      throw bad_input("expected `motiongpt " + cmd + " " + verb + " [FILE]`").field(cmd);
    return std::vector<std::string>(rest.begin() + 1, rest.end());
  };
  if (cmd == "config") return run_command(*find_stage("config-show"), sub("show"), "config show");
  if (cmd == "pipeline") return run_pipeline_command(sub("run"));
  const Stage* stage = find_stage(cmd);
  if (!stage) {
    std::vector<std::string> names = {"pipeline", "config"};
    for (const auto& s : all_stages()) names.push_back(s.name);
    Error e = bad_input("unknown command '" + cmd + "'");
    std::string near = config::closest(cmd, names);
    e.hint(near.empty() ? "run `motiongpt --help`" : "did you mean '" + near + "'?");
    throw e;
  }
  return run_command(*stage, rest, cmd);
}

}  // namespace

int run_cli(const std::vector<std::string>& args) {
  try {
    return dispatch(args);
  } catch (const Error& e) {
    log_fatal(std::string("motiongpt: error: ") + e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    log_fatal(std::string("motiongpt: internal error: ") + e.what());
    return kExitInternal;
  }
}

}  // namespace mg
