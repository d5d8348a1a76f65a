// Writing and verifying checkpoint manifests (format: manifest.h). Verification checks
// sizes first (cheap, catches truncation) and then every checksum.
#include "checkpoints/store/manifest.h"

#include <algorithm>
#include <filesystem>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_writer.h"
#include "core/json.h"
#include "core/sha256.h"

namespace mg {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFormat = "motiongpt-checkpoint";
constexpr int64_t kVersion = 1;

// Regular files under `dir` (relative paths, sorted); fsyncs subfolders on the way.
std::vector<std::string> collect_files(const std::string& dir) {
  std::vector<std::string> files;
  std::vector<std::string> subdirs;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    std::string rel = fs::relative(entry.path(), dir).generic_string();
    if (entry.is_symlink() || !(entry.is_regular_file() || entry.is_directory()))
      throw internal_error("checkpoint entry is not a regular file or folder").file(entry.path().string());
    if (entry.is_directory()) subdirs.push_back(entry.path().string());
    else files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) fsync_path(dir + "/" + f);
  for (const std::string& d : subdirs) fsync_path(d);
  return files;
}

void write_and_sync(const std::string& path, const std::string& content) {
  FileWriter out(path);
  out.write(content);
  out.sync();
  out.close();
}

// A manifest path must stay inside the checkpoint directory.
bool safe_relative(const std::string& rel) {
  if (rel.empty() || rel[0] == '/') return false;
  for (const auto& part : fs::path(rel))
    if (part == ".." || part == ".") return false;
  return true;
}

}  // namespace

void write_checkpoint_manifest(const std::string& dir, int64_t step) {
  Json files = Json::object();
  for (const std::string& rel : collect_files(dir)) {
    if (rel == CheckpointStore::kManifest)
      throw internal_error("MANIFEST.json is written by the checkpoint store").file(dir);
    const std::string path = dir + "/" + rel;
    Json entry = Json::object();
    entry["bytes"] = Json(uint64_t(fs::file_size(path)));
    entry["sha256"] = sha256_file(path);
    files[rel] = entry;
  }
  Json manifest = Json::object();
  manifest["format"] = kFormat;
  manifest["version"] = Json(kVersion);
  manifest["step"] = Json(step);
  manifest["files"] = files;
  write_and_sync(dir + "/" + CheckpointStore::kManifest, manifest.dump(2) + "\n");
  fsync_path(dir);
}

std::string CheckpointStore::verify(const std::string& dir) {
  const std::string manifest_path = dir + "/" + kManifest;
  if (!fs::is_regular_file(manifest_path)) return "MANIFEST.json is missing";
  Json m;
  try {
    m = Json::parse(read_file(manifest_path), manifest_path);
  } catch (const Error& e) {
    return std::string("MANIFEST.json is unreadable: ") + e.what();
  }
  if (!m.is_object() || !m.contains("format") || !m.at("format").is_string() ||
      m.at("format").as_string() != kFormat || !m.contains("version") ||
      !m.at("version").is_integer() || m.at("version").as_int() != kVersion)
    return std::string("MANIFEST.json is not a version-1 ") + kFormat + " manifest";
  if (!m.contains("step") || !m.at("step").is_integer() || !m.contains("files") ||
      !m.at("files").is_object())
    return "MANIFEST.json lacks \"step\" or \"files\"";
  const int64_t named = step_of(dir);
  if (named >= 0 && m.at("step").as_int() != named)
    return "MANIFEST.json is for step " + std::to_string(m.at("step").as_int());
  const Json::Object& files = m.at("files").as_object();
  for (const auto& [rel, entry] : files) {
    if (!safe_relative(rel)) return "MANIFEST.json lists an unsafe path \"" + rel + "\"";
    if (!entry.is_object() || !entry.contains("bytes") || !entry.at("bytes").is_integer() ||
        !entry.contains("sha256") || !entry.at("sha256").is_string())
      return "MANIFEST.json entry \"" + rel + "\" lacks bytes/sha256";
    const std::string path = dir + "/" + rel;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return rel + " is missing";
    uintmax_t size = fs::file_size(path, ec);
    if (ec || int64_t(size) != entry.at("bytes").as_int())
      return rel + " has " + std::to_string(size) + " bytes, the manifest says " +
             std::to_string(entry.at("bytes").as_int());
  }
  for (const auto& [rel, entry] : files) {
    std::string digest;
    try {
      digest = sha256_file(dir + "/" + rel);
    } catch (const Error& e) {
      return rel + " is unreadable: " + e.what();
    }
    if (digest != entry.at("sha256").as_string()) return rel + " fails its sha256 check";
  }
  return "";
}

}  // namespace mg
