#pragma once
// A stage is one recipe of the pipeline (prepare, vqvae-train, ...) or a stand-alone
// command (export, decode, lm, ...). Each lives in its own <name>_stage.cpp and is listed
// once in registry.cpp. The stage runner uses `inputs`/`outputs` to decide whether a
// stage is up to date: it records a stamp (sha256 of the stage's result-deciding config
// and of every input, plus the state of every output) and skips the stage while the
// stamp matches (runner.h).
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pipeline/config/config.h"

namespace mg {

// A stage-specific command-line flag: `--name VALUE`, or `--name` alone for a switch.
struct StageFlag {
  std::string name;           // without the leading dashes
  std::string help;
  bool takes_value = true;
  std::string default_value;  // used when the flag is absent
};

// Parsed flags for one invocation. get() returns the default for an absent flag.
class StageArgs {
 public:
  StageArgs() = default;
  StageArgs(std::map<std::string, std::string> values, std::vector<StageFlag> flags)
      : values_(std::move(values)), flags_(std::move(flags)) {}
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string get(const std::string& name) const;
  // Integer value; throws mg::Error (exit 2) naming the flag when it is not an integer.
  int64_t get_int(const std::string& name) const;
  // The given flags in argv form ("--text", "a person waves", "--from-split"): what a
  // stage that re-launches itself under mpirun passes on.
  std::vector<std::string> as_argv() const;

 private:
  std::map<std::string, std::string> values_;
  std::vector<StageFlag> flags_;
};

struct Stage {
  std::string name;                    // CLI verb, e.g. "prepare"
  std::string summary;                 // one line for `motiongpt --help`
  std::string usage;                   // extra help text for `motiongpt NAME --help`
  bool in_pipeline = false;            // part of `pipeline run`, in registry order
  bool needs_config = true;            // false for commands that take only flags
  bool log_file = true;                // appends its log to <work_dir>/logs/<name>.log
  std::vector<std::string> sections;   // config sections that affect the outputs
  // Keys of those sections that cannot change the outputs ("vqvae.train.log_every", or a
  // sub-section whose effect reaches the stage only through an input file, such as
  // "vqvae.train" for tokenize): left out of the fingerprint (result_config_text).
  std::vector<std::string> excluded_keys;
  // A command outside the pipeline that writes into run.work_dir (pipeline stages always
  // do): it holds the work-dir lock while it runs.
  bool writes_work_dir = false;
  std::vector<StageFlag> flags;
  // The flags `pipeline run` gives the stage (generate: --from-split).
  std::map<std::string, std::string> pipeline_flags;
  // Files (or folders) the stage reads / writes, resolved from the config.
  std::function<std::vector<std::string>(const Config&)> inputs;
  std::function<std::vector<std::string>(const Config&)> outputs;
  // Runs the stage; returns the process exit code (0 on success). Throws mg::Error on
  // bad input. `args` holds the parsed flags.
  std::function<int(const Config&, const StageArgs&)> run;
};

// Runs `stage` with its log also appended to <work_dir>/logs/<stage>.log (when it has
// a config and Stage::log_file is set); the log file in use before is restored after.
int run_stage_logged(const Stage& stage, const Config& config, const StageArgs& args);

// Every stage and command, pipeline stages first in pipeline order.
const std::vector<Stage>& all_stages();
// nullptr if unknown.
const Stage* find_stage(const std::string& name);

}  // namespace mg
