#include "trainer/training/trainer_state.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/build_info.h"
#include "core/error.h"
#include "core/json.h"
#include "core/random.h"
#include "core/sha256.h"

namespace mg {

namespace {
constexpr const char* kFormat = "motiongpt.trainer_state";
constexpr int kVersion = 1;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}
}  // namespace

std::string TrainerState::to_json() const {
  Json j = Json::object();
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["recipe"] = recipe;
  j["step"] = step;
  j["world_size"] = world_size;
  j["epoch"] = epoch;
  j["elapsed_s"] = elapsed_s;
  j["items_seen"] = items_seen;
  j["fingerprint"] = fingerprint;
  j["fingerprint_sha256"] = sha256_hex(fingerprint);
  Json l = Json::object();
  for (const auto& [k, v] : last)
    if (std::isfinite(v)) l[k] = v;
  j["last"] = l;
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
    throw bad_input(std::string("not a version-") + std::to_string(kVersion) + " " + kFormat + " file")
        .file(source);
  TrainerState s;
  s.recipe = key("recipe").as_string("recipe");
  s.step = key("step").as_int("step");
  s.world_size = int(key("world_size").as_int("world_size"));
  s.epoch = key("epoch").as_int("epoch");
  s.elapsed_s = key("elapsed_s").as_double("elapsed_s");
  s.items_seen = key("items_seen").as_int("items_seen");
  s.fingerprint = key("fingerprint").as_string("fingerprint");
  if (key("fingerprint_sha256").as_string("fingerprint_sha256") != sha256_hex(s.fingerprint))
    throw bad_input("fingerprint_sha256 does not match the fingerprint").file(source).field("fingerprint");
  for (const auto& [k, v] : key("last").as_object("last")) s.last[k] = v.as_double("last." + k);
  if (s.step < 0 || s.world_size < 1) throw bad_input("negative step or world size").file(source);
  return s;
}

std::string first_difference(const std::string& saved, const std::string& current) {
  const auto a = lines_of(saved), b = lines_of(current);
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "<none>", y = i < b.size() ? b[i] : "<none>";
    if (x != y) return "checkpoint has '" + x + "', this run has '" + y + "'";
  }
  return "";
}

void check_resumable(const TrainerState& saved, const std::string& recipe,
                     const std::string& fingerprint, bool allow_mismatch, const std::string& dir,
                     const std::string& field) {
  if (saved.recipe != recipe)
    throw bad_input("cannot resume: this is a " + saved.recipe + " checkpoint, not " + recipe)
        .file(dir).field(field);
  const std::string diff = first_difference(saved.fingerprint, fingerprint);
  if (diff.empty()) return;
  if (allow_mismatch) {
    spdlog::warn("resuming from {} although the settings changed: {} (allow_resume_mismatch)", dir, diff);
    return;
  }
  throw bad_input("cannot resume: the settings changed: " + diff).file(dir).field(field)
      .hint("restore the original settings, start over with resume: never in a new output "
            "folder, or allow it with allow_resume_mismatch");
}

uint64_t step_seed(int64_t seed, int rank, int64_t step) {
  return seed_for(uint64_t(seed), {uint64_t(rank), uint64_t(step)});
}

}  // namespace mg
