// A Hugging Face weight folder: one model.safetensors, or the shards named by
// model.safetensors.index.json ({"metadata": {...}, "weight_map": {tensor: shard}}).
// Everything the index claims is checked against the shards when the folder is opened.
#include <filesystem>
#include <set>

#include <spdlog/spdlog.h>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"

namespace mg {
namespace fs = std::filesystem;
namespace {

constexpr const char* kSingleFile = "model.safetensors";
constexpr const char* kIndexFile = "model.safetensors.index.json";

// The index's weight_map, validated: every shard a plain file name inside the folder.
std::map<std::string, std::string> read_weight_map(const std::string& index_path) {
  Json index = Json::parse(read_file(index_path), index_path);
  if (!index.is_object() || !index.contains("weight_map") || !index.at("weight_map").is_object())
    throw bad_input("expected an object with a \"weight_map\" object").file(index_path);
  std::map<std::string, std::string> map;
  for (const auto& [tensor, shard] : index.at("weight_map").as_object()) {
    if (!shard.is_string())
      throw bad_input("shard name must be a string").file(index_path).field("weight_map." + tensor);
    const std::string& s = shard.as_string();
    if (s.empty() || s == "." || s == ".." || s.find('/') != std::string::npos)
      throw bad_input("shard \"" + s + "\" is not a file name in the model folder")
          .file(index_path).field("weight_map." + tensor);
    map.emplace(tensor, s);
  }
  if (map.empty()) throw bad_input("\"weight_map\" is empty").file(index_path);
  return map;
}

}  // namespace

WeightSet WeightSet::open_dir(const std::string& dir) {
  WeightSet ws;
  ws.dir_ = dir;
  const std::string single = dir + "/" + kSingleFile;
  const std::string index_path = dir + "/" + kIndexFile;
  if (fs::is_regular_file(single)) {
    ws.files_.push_back(SafetensorsFile::open(single));
  } else if (fs::is_regular_file(index_path)) {
    std::map<std::string, std::string> weight_map = read_weight_map(index_path);
    std::map<std::string, std::shared_ptr<SafetensorsFile>> shards;
    for (const auto& [tensor, shard] : weight_map) {
      if (shards.count(shard)) continue;
      const std::string shard_path = dir + "/" + shard;
      if (!fs::is_regular_file(shard_path))
        throw bad_input("missing shard " + shard + " (it holds tensor " + tensor + ")")
            .file(index_path).hint("the download is incomplete");
      shards.emplace(shard, SafetensorsFile::open(shard_path));
      ws.files_.push_back(shards.at(shard));
    }
    for (const auto& [tensor, shard] : weight_map)
      if (!shards.at(shard)->find(tensor))
        throw bad_input("the index maps tensor " + tensor + " to " + shard +
                        ", which does not contain it").file(index_path);
    size_t unlisted = 0;
    for (const auto& file : ws.files_)
      for (const TensorView& t : file->tensors()) unlisted += weight_map.count(t.name) == 0;
    if (unlisted > 0)
      spdlog::warn("{}: {} tensors in the shards are not listed in the index; using them too",
                   index_path, unlisted);
  } else {
    throw bad_input("no model weights found").file(dir)
        .hint(std::string("expected ") + kSingleFile + " or " + kIndexFile);
  }
  for (const auto& file : ws.files_) {
    for (const TensorView& t : file->tensors()) {
      auto [it, fresh] = ws.by_name_.emplace(t.name, &t);
      if (!fresh)
        throw bad_input("tensor " + t.name + " is in two shards: " +
                        fs::path(ws.file_of(*it->second)).filename().string() + " and " +
                        fs::path(file->path()).filename().string()).file(dir);
    }
  }
  return ws;
}

std::string WeightSet::file_of(const TensorView& view) const {
  for (const auto& file : files_)
    if (file->find(view.name) == &view) return file->path();
  return "";
}

const TensorView* WeightSet::find(const std::string& name) const {
  auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second;
}

const TensorView& WeightSet::get(const std::string& name) const {
  const TensorView* t = find(name);
  if (!t) throw bad_input("missing tensor " + name).file(dir_);
  return *t;
}

std::vector<std::string> WeightSet::names() const {
  std::vector<std::string> out;
  for (const auto& kv : by_name_) out.push_back(kv.first);
  return out;
}

uint64_t WeightSet::total_bytes() const {
  uint64_t n = 0;
  for (const auto& kv : by_name_) n += kv.second->nbytes;
  return n;
}

}  // namespace mg
