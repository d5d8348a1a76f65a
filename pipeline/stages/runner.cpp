#include "pipeline/stages/runner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_hash.h"
#include "core/json.h"
#include "core/sha256.h"

namespace mg {
namespace fs = std::filesystem;


std::string stamp_path(const Stage& stage, const Config& config) {
  return config.in_work_dir(".stamps/" + stage.name + ".json");
}

std::string stage_fingerprint(const Stage& stage, const Config& config) {
  Sha256 h;
  h.update("stage " + stage.name + "\n");
  h.update("seed " + std::to_string(config.run.seed) + " device " + config.run.device + "\n");
  for (const auto& s : stage.sections) h.update(dump_config(config, s));
  if (stage.inputs)
    for (const auto& in : stage.inputs(config)) h.update(in + "=" + hash_input_path(in) + "\n");
  return h.hex();
}

bool stage_up_to_date(const Stage& stage, const Config& config) {
  std::error_code ec;
  if (stage.outputs)
    for (const auto& out : stage.outputs(config))
      if (!fs::exists(out, ec)) return false;
  const std::string path = stamp_path(stage, config);
  if (!fs::exists(path, ec)) return false;
  try {
    Json stamp = Json::parse(read_file(path), path);
    return stamp.at("fingerprint").as_string() == stage_fingerprint(stage, config);
  } catch (const Error&) {
    return false;  // an unreadable stamp just means "run again"
  }
}

void record_stamp(const Stage& stage, const Config& config) {
  Json stamp = Json::object();
  stamp["stage"] = stage.name;
  stamp["fingerprint"] = stage_fingerprint(stage, config);
  Json outs = Json::array();
  if (stage.outputs)
    for (const auto& o : stage.outputs(config)) outs.push_back(o);
  stamp["outputs"] = outs;
  write_file_atomically(stamp_path(stage, config), stamp.dump(2) + "\n");
}

int run_pipeline(const Config& config, const PipelineRange& range) {
  std::vector<const Stage*> stages;
  for (const auto& s : all_stages())
    if (s.in_pipeline) stages.push_back(&s);
  auto index_of = [&](const std::string& name, size_t fallback) {
    if (name.empty()) return fallback;
    for (size_t i = 0; i < stages.size(); ++i)
      if (stages[i]->name == name) return i;
    std::string names;
    for (auto* s : stages) names += (names.empty() ? "" : ", ") + s->name;
    throw bad_input("unknown pipeline stage '" + name + "'").hint("stages: " + names);
  };
  size_t first = index_of(range.from, 0), last = index_of(range.to, stages.size() - 1);
  if (first > last) throw bad_input("--from " + range.from + " comes after --to " + range.to);

  make_dirs(config.run.work_dir);
  write_file_atomically(config.in_work_dir("config.yaml"),
                        "# resolved from " + config.source + "\n" + dump_config(config));
  int ran = 0;
  for (size_t i = first; i <= last; ++i) {
    const Stage& s = *stages[i];
    if (!range.force && stage_up_to_date(s, config)) {
      spdlog::info("[{}/{}] {}: up to date, skipped", i + 1, stages.size(), s.name);
      continue;
    }
    spdlog::info("[{}/{}] {}: running", i + 1, stages.size(), s.name);
    auto t0 = std::chrono::steady_clock::now();
    int rc = run_stage_logged(s, config, StageArgs(s.pipeline_flags, s.flags));
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc == kExitStopped) {
      spdlog::warn("{} stopped by a signal after {:.1f} s with its checkpoint saved; the pipeline stops "
                   "here. Run the same `pipeline run` command again to resume it.", s.name, secs);
      return rc;
    }
    if (rc != kExitOk) {
      spdlog::error("{} failed with exit code {} after {:.1f} s", s.name, rc, secs);
      return rc;
    }
    record_stamp(s, config);
    ++ran;
    spdlog::info("[{}/{}] {}: done in {:.1f} s", i + 1, stages.size(), s.name, secs);
  }
  if (ran == 0) spdlog::info("pipeline: everything is up to date, nothing to do");
  return 0;
}

}  // namespace mg
