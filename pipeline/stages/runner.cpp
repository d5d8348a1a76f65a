#include "pipeline/stages/runner.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_digest_cache.h"
#include "core/input_hash.h"
#include "core/json.h"
#include "core/sha256.h"
#include "pipeline/stages/stage_process.h"
#include "pipeline/stages/work_dir_session.h"
#include "trainer/runtime/launch_defaults/omp_defaults.h"

namespace mg {
namespace fs = std::filesystem;

namespace {

constexpr int64_t kStampVersion = 2;

// The state of an output as a stamp records it: a file's size, modification time and
// inode (a rewrite, a truncation or a replacement changes one); a folder's listing.
std::string output_state(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return hash_input_path(path);
  FileState s;
  if (!stat_file(path, s)) return "missing";
  return "file " + std::to_string(s.size) + " " + std::to_string(s.mtime_ns) + " " + std::to_string(s.inode);
}

std::vector<std::string> outputs_of(const Stage& stage, const Config& config) {
  return stage.outputs ? stage.outputs(config) : std::vector<std::string>{};
}

}  // namespace

std::string stamp_path(const Stage& stage, const Config& config) {
  return config.in_work_dir(".stamps/" + stage.name + ".json");
}

std::string stage_fingerprint(const Stage& stage, const Config& config) {
  Sha256 h;
  h.update("stage " + stage.name + "\n");
  h.update("seed " + std::to_string(config.run.seed) + " device " + config.run.device + "\n");
  h.update(result_config_text(config, stage.sections, stage.excluded_keys));
  if (stage.inputs)
    for (const auto& in : stage.inputs(config)) h.update(in + "=" + hash_input_path(in) + "\n");
  return h.hex();
}

StampCheck check_stamp(const Stage& stage, const Config& config) {
  StampCheck check;
  check.fingerprint = stage_fingerprint(stage, config);
  const std::string path = stamp_path(stage, config);
  std::error_code ec;
  if (!fs::exists(path, ec)) return check;
  try {
    const Json stamp = Json::parse(read_file(path), path);
    if (stamp.at("version").as_int() != kStampVersion) return check;
    if (stamp.at("fingerprint").as_string() != check.fingerprint) return check;
    const Json& recorded = stamp.at("outputs");
    const std::vector<std::string> outputs = outputs_of(stage, config);
    if (recorded.size() != outputs.size()) return check;
    for (const std::string& out : outputs)
      if (!recorded.contains(out) || recorded.at(out).as_string() != output_state(out)) return check;
    check.up_to_date = true;
  } catch (const Error&) {
    // An unreadable stamp just means "run again".
  }
  return check;
}

void record_stamp(const Stage& stage, const Config& config, const std::string& fingerprint) {
  Json stamp = Json::object();
  stamp["version"] = kStampVersion;
  stamp["stage"] = stage.name;
  stamp["fingerprint"] = fingerprint;
  Json outs = Json::object();
  for (const auto& o : outputs_of(stage, config)) outs[o] = output_state(o);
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

  WorkDirSession session(config, "pipeline run");
  write_file_atomically(config.in_work_dir("config.yaml"),
                        "# resolved from " + config.source + "\n" + dump_config(config));
  int ran = 0;
  for (size_t i = first; i <= last; ++i) {
    const Stage& s = *stages[i];
    const StampCheck check = check_stamp(s, config);
    if (!range.force && check.up_to_date) {
      spdlog::info("[{}/{}] {}: up to date, skipped", i + 1, stages.size(), s.name);
      continue;
    }
    spdlog::info("[{}/{}] {}: running", i + 1, stages.size(), s.name);
    for (const auto& out : outputs_of(s, config)) remove_stale_partials(out);
    auto t0 = std::chrono::steady_clock::now();
    const StageArgs args(s.pipeline_flags, s.flags);
    // libgomp reads its wait policy once per process, so a stage whose work wants another
    // policy than this process's runs in a process of its own (omp_defaults.h).
    int rc = 0;
    if (omp_defaults_differ(omp_work_of(s.name))) {
      spdlog::info("{}: in a process of its own, for the OpenMP wait policy of its work", s.name);
      rc = run_stage_process(config, {s.name, config.in_work_dir("logs/" + s.name + ".config.yaml"), args.as_argv()},
                             {}, "");
    } else {
      rc = run_stage_logged(s, config, args);
    }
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
    record_stamp(s, config, check.fingerprint);
    session.save_hash_cache();
    ++ran;
    spdlog::info("[{}/{}] {}: done in {:.1f} s", i + 1, stages.size(), s.name, secs);
  }
  if (ran == 0) spdlog::info("pipeline: everything is up to date, nothing to do");
  // Where a user looks first: the pages that play the motions beside the numbers.
  for (const std::string& page : {config.in_work_dir(config.evaluate.output) + "/report.html",
                                  config.in_work_dir(config.generate.output) + "/report.html"})
    if (std::filesystem::exists(page)) spdlog::info("pipeline: open {} in a browser", page);
  spdlog::debug("pipeline: {} input files read and hashed", FileDigestCache::process().files_hashed());
  return 0;
}

int run_stage_command(const Stage& stage, const Config& config, const StageArgs& args) {
  if (!stage.in_pipeline && !stage.writes_work_dir) return run_stage_logged(stage, config, args);
  WorkDirSession session(config, stage.name);
  for (const auto& out : outputs_of(stage, config)) remove_stale_partials(out);
  return run_stage_logged(stage, config, args);
}

}  // namespace mg
