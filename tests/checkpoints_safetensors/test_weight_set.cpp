// Hugging Face weight folders: one model.safetensors, or shards listed by
// model.safetensors.index.json, and the errors an inconsistent folder must give.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// Writes a shard holding F32 tensors `names`, tensor k filled with value base + k.
void write_shard(const std::string& path, const std::vector<std::string>& names, float base) {
  std::vector<std::vector<float>> data;
  for (size_t k = 0; k < names.size(); ++k) data.emplace_back(4, base + float(k));
  SafetensorsWriter w;
  for (size_t k = 0; k < names.size(); ++k) w.add(names[k], DType::F32, {2, 2}, data[k].data(), 16);
  w.write(path);
}

std::string index_json(const std::vector<std::pair<std::string, std::string>>& map) {
  std::string s = "{\"metadata\": {\"total_size\": 48}, \"weight_map\": {";
  for (size_t i = 0; i < map.size(); ++i)
    s += (i ? ", \"" : "\"") + map[i].first + "\": \"" + map[i].second + "\"";
  return s + "}}";
}

float first_value(const TensorView& t) {
  float v;
  std::memcpy(&v, t.data, 4);
  return v;
}

// Expects open_dir to fail with BadInput mentioning `needle`.
void expect_dir_error(const std::string& dir, const std::string& needle) {
  try {
    WeightSet::open_dir(dir);
    ADD_FAILURE() << "accepted, expected: " << needle;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(WeightSet, SingleFile) {
  test::TempDir tmp("ws");
  write_shard(tmp / "model.safetensors", {"a", "b"}, 1);
  WeightSet ws = WeightSet::open_dir(tmp.path());
  EXPECT_EQ(ws.names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(first_value(ws.get("b")), 2.0f);
  EXPECT_EQ(ws.total_bytes(), 32u);
  EXPECT_EQ(ws.find("c"), nullptr);
  EXPECT_THROW(ws.get("c"), Error);
  EXPECT_EQ(ws.file_of(ws.get("a")), tmp / "model.safetensors");
}

TEST(WeightSet, Sharded) {
  test::TempDir tmp("ws");
  write_shard(tmp / "model-00001-of-00002.safetensors", {"x.0", "x.1"}, 10);
  write_shard(tmp / "model-00002-of-00002.safetensors", {"y"}, 20);
  write_file_atomically(tmp / "model.safetensors.index.json",
                        index_json({{"x.0", "model-00001-of-00002.safetensors"},
                                    {"x.1", "model-00001-of-00002.safetensors"},
                                    {"y", "model-00002-of-00002.safetensors"}}));
  WeightSet ws = WeightSet::open_dir(tmp.path());
  EXPECT_EQ(ws.names(), (std::vector<std::string>{"x.0", "x.1", "y"}));
  EXPECT_EQ(first_value(ws.get("x.1")), 11.0f);
  EXPECT_EQ(first_value(ws.get("y")), 20.0f);
  EXPECT_EQ(ws.files().size(), 2u);
  EXPECT_EQ(ws.total_bytes(), 48u);
  EXPECT_EQ(ws.file_of(ws.get("y")), tmp / "model-00002-of-00002.safetensors");
  // A copy keeps the mappings alive and its views valid.
  WeightSet copy = ws;
  ws = WeightSet();
  EXPECT_EQ(first_value(copy.get("x.0")), 10.0f);
}

TEST(WeightSet, MissingShard) {
  test::TempDir tmp("ws");
  write_shard(tmp / "s1.safetensors", {"a"}, 0);
  write_file_atomically(tmp / "model.safetensors.index.json",
                        index_json({{"a", "s1.safetensors"}, {"b", "s2.safetensors"}}));
  expect_dir_error(tmp.path(), "missing shard s2.safetensors (it holds tensor b)");
}

TEST(WeightSet, TensorNotInItsShard) {
  test::TempDir tmp("ws");
  write_shard(tmp / "s1.safetensors", {"a"}, 0);
  write_shard(tmp / "s2.safetensors", {"b"}, 0);
  write_file_atomically(tmp / "model.safetensors.index.json",
                        index_json({{"a", "s1.safetensors"}, {"b", "s1.safetensors"},
                                    {"c", "s2.safetensors"}}));
  expect_dir_error(tmp.path(), "maps tensor b to s1.safetensors, which does not contain it");
}

TEST(WeightSet, DuplicateAcrossShards) {
  test::TempDir tmp("ws");
  write_shard(tmp / "s1.safetensors", {"a", "b"}, 0);
  write_shard(tmp / "s2.safetensors", {"b"}, 0);
  write_file_atomically(tmp / "model.safetensors.index.json",
                        index_json({{"a", "s1.safetensors"}, {"b", "s2.safetensors"}}));
  expect_dir_error(tmp.path(), "tensor b is in two shards: ");
}

TEST(WeightSet, BadIndexOrFolder) {
  test::TempDir tmp("ws");
  expect_dir_error(tmp.path(), "no model weights found");
  const std::string index = tmp / "model.safetensors.index.json";
  write_file_atomically(index, "{\"weight_map\": ");
  expect_dir_error(tmp.path(), "invalid JSON");
  write_file_atomically(index, "{\"metadata\": {}}");
  expect_dir_error(tmp.path(), "\"weight_map\"");
  write_file_atomically(index, "{\"weight_map\": {}}");
  expect_dir_error(tmp.path(), "is empty");
  write_file_atomically(index, "{\"weight_map\": {\"a\": 3}}");
  expect_dir_error(tmp.path(), "must be a string");
  write_file_atomically(index, "{\"weight_map\": {\"a\": \"../model.safetensors\"}}");
  expect_dir_error(tmp.path(), "not a file name in the model folder");
  // A damaged shard is reported by the shard's own path.
  write_file_atomically(tmp / "s.safetensors", "garbage!garbage!");
  write_file_atomically(index, "{\"weight_map\": {\"a\": \"s.safetensors\"}}");
  expect_dir_error(tmp.path(), tmp / "s.safetensors");
}

}  // namespace
}  // namespace mg
