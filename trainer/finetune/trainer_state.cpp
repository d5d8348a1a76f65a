#include "trainer/finetune/trainer_state.h"

#include <sstream>
#include <vector>

#include "core/build_info.h"
#include "core/error.h"
#include "core/json.h"
#include "trainer/finetune/sampler.h"

namespace mg {

namespace {
constexpr const char* kFormat = "motiongpt.finetune_state";
constexpr int kVersion = 1;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}
}  // namespace

uint64_t step_seed(int64_t seed, int rank, int64_t step) {
  return mix64(mix64(mix64(uint64_t(seed)) ^ uint64_t(rank)) ^ uint64_t(step));
}

std::string TrainerState::to_json() const {
  Json j = Json::object();
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["step"] = step;
  j["world_size"] = world_size;
  j["global_batch"] = global_batch;
  j["micro_batch"] = micro_batch;
  j["seed"] = seed;
  j["epoch"] = epoch;
  j["config_sha256"] = config_sha256;
  j["config"] = config;
  j["elapsed_s"] = elapsed_s;
  j["tokens_seen"] = tokens_seen;
  j["rng"] = "torch manual_seed(step_seed(seed, rank, step)) before every step";
  j["motiongpt_version"] = build_version();  // the build that wrote it; not compared on resume
  return j.dump(2) + "\n";
}

TrainerState TrainerState::from_json(const std::string& text, const std::string& source) {
  Json j = Json::parse(text, source);
  auto key = [&](const char* k) -> const Json& {
    if (!j.contains(k)) throw bad_input(std::string("missing key '") + k + "'").file(source);
    return j.at(k);
  };
  if (key("format").as_string("format") != kFormat || key("version").as_int("version") != kVersion)
    throw bad_input("not a version-1 motiongpt.finetune_state file").file(source);
  TrainerState s;
  s.step = key("step").as_int("step");
  s.world_size = int(key("world_size").as_int("world_size"));
  s.global_batch = int(key("global_batch").as_int("global_batch"));
  s.micro_batch = int(key("micro_batch").as_int("micro_batch"));
  s.seed = key("seed").as_int("seed");
  s.epoch = key("epoch").as_int("epoch");
  s.config_sha256 = key("config_sha256").as_string("config_sha256");
  s.config = key("config").as_string("config");
  s.elapsed_s = key("elapsed_s").as_double("elapsed_s");
  s.tokens_seen = key("tokens_seen").as_int("tokens_seen");
  if (s.step < 0 || s.world_size < 1) throw bad_input("negative step or world size").file(source);
  return s;
}

std::string first_difference(const std::string& saved, const std::string& current) {
  auto a = lines_of(saved), b = lines_of(current);
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    std::string x = i < a.size() ? a[i] : "<none>", y = i < b.size() ? b[i] : "<none>";
    if (x != y) return "checkpoint has '" + x + "', the config has '" + y + "'";
  }
  return "";
}

}  // namespace mg
