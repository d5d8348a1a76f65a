#pragma once
// Small helpers the benchmark programs share: the CPU's name for every figure, a child
// command's output, the process's memory counters, and "key value" lines of a child.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace mg::bench {

// /proc/cpuinfo "model name" (what lscpu calls Model name).
inline std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// stdout of `cmd` (through /bin/sh).
inline std::string run_capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  return out;
}

// A /proc/self/status counter in kB ("VmRSS:", "VmHWM:"), -1 when absent.
inline int64_t status_kib(const char* key) {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind(key, 0) == 0) return std::stoll(line.substr(std::string(key).size()));
  return -1;
}

// The number after "key " in a child's output, -1 when absent.
inline double field_of(const std::string& out, const std::string& key) {
  const auto pos = out.find(key + " ");
  return pos == std::string::npos ? -1 : std::stod(out.substr(pos + key.size() + 1));
}

}  // namespace mg::bench
