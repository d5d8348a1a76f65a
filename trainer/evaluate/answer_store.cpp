#include "trainer/evaluate/answer_store.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"

namespace mg {

namespace {
constexpr const char* kFormat = "motiongpt.evaluate.answers";
constexpr int64_t kVersion = 1;
}  // namespace

std::string AnswerStore::path_of(const std::string& part) const { return dir_ + "/" + part + ".json"; }

std::optional<std::vector<Answer>> AnswerStore::load(const std::string& part, size_t prompts) const {
  const std::string path = path_of(part);
  if (dir_.empty() || !std::filesystem::is_regular_file(path)) return std::nullopt;
  const Json j = Json::parse(read_file(path), path);
  auto field = [&](const std::string& key) -> const Json& {
    if (!j.contains(key)) throw bad_input("missing field").file(path).field(key);
    return j.at(key);
  };
  if (field("format").as_string("format") != kFormat || field("version").as_int("version") != kVersion)
    throw bad_input("not a version-1 " + std::string(kFormat) + " file").file(path).field("format");
  if (field("fingerprint").as_string("fingerprint") != fingerprint_) {
    spdlog::warn("evaluate: {} was made with other settings or inputs; generating {} again", path, part);
    return std::nullopt;
  }
  const Json::Array& rows = field("answers").as_array("answers");
  if (rows.size() != prompts)
    throw bad_input("holds " + std::to_string(rows.size()) + " answers, the part has " + std::to_string(prompts) +
                    " prompts").file(path).field("answers");
  std::vector<Answer> out(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string what = "answers[" + std::to_string(i) + "]";
    const Json& r = rows[i];
    if (!r.contains("parsed") || !r.contains("codes")) throw bad_input("needs parsed and codes").file(path).field(what);
    out[i].parsed = r.at("parsed").as_bool(what + ".parsed");
    for (const Json& c : r.at("codes").as_array(what + ".codes")) {
      const int64_t v = c.as_int(what + ".codes");
      if (v < 0) throw bad_input("negative code").file(path).field(what + ".codes");
      out[i].codes.push_back(v);
    }
    if (r.contains("text")) out[i].text = r.at("text").as_string(what + ".text");
  }
  return out;
}

void AnswerStore::save(const std::string& part, const std::vector<Answer>& answers) const {
  if (dir_.empty()) return;
  Json j = Json::object();
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["fingerprint"] = fingerprint_;
  j["part"] = part;
  Json rows = Json::array();
  for (const Answer& a : answers) {
    Json r = Json::object();
    r["parsed"] = a.parsed;
    r["codes"] = Json::array_of(a.codes);
    if (!a.text.empty()) r["text"] = a.text;
    rows.push_back(std::move(r));
  }
  j["answers"] = std::move(rows);
  make_dirs(dir_);
  write_file_atomically(path_of(part), j.dump());
}

void AnswerStore::remove_all() const {
  if (dir_.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
  if (ec) spdlog::warn("evaluate: could not remove {}: {}", dir_, ec.message());
}

}  // namespace mg
