#pragma once
// Command-line front end: `motiongpt <stage> --config FILE [--set a.b=v ...] [flags]`,
// `motiongpt config show [FILE]`, `motiongpt pipeline run [FILE] [--from S] [--to S]`.
#include <string>
#include <vector>

namespace mg {

// Parses and runs one invocation; returns the process exit code. Never throws.
int run_cli(const std::vector<std::string>& args);

}  // namespace mg
