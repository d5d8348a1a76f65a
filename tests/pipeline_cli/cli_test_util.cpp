#include "tests/pipeline_cli/cli_test_util.h"

#include <regex>
#include <sstream>

#include "core/atomic_file.h"

namespace mg::test {

CommandResult motiongpt_in(const std::string& dir, const std::string& args, const std::string& env) {
  return run_command("cd '" + dir + "' && " + env + (env.empty() ? "" : " ") + motiongpt_bin() + " " + args);
}

std::string write_tiny_config(const std::string& dir, const std::string& name, const std::string& run,
                              const std::string& sections) {
  const std::string path = dir + "/" + name + ".yaml";
  write_file_atomically(path, "run:\n  work_dir: " + dir + "/" + name + "\n" + run +
                                  "data:\n  source: synthetic\n  synthetic:\n    clips_per_family: 2\n" + sections);
  return path;
}

bool has_dated_log_line(const std::string& text) {
  static const std::regex dated(R"(^\d{4}-\d{2}-\d{2} \d{2}:\d{2}:\d{2}\.\d{3} [TDIWE] )");
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (std::regex_search(line, dated)) return true;
  return false;
}

}  // namespace mg::test
