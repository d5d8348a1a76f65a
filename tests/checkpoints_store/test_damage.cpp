// latest_valid() and verify() on damaged checkpoint folders: every kind of damage is
// detected, named, and skipped in favour of the newest intact checkpoint.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/json.h"
#include "tests/checkpoints_store/store_test_util.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

// Three good checkpoints (100, 200, 300); LATEST names 300.
class Damaged : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int64_t step : {100, 200, 300})
      store_.save(step, [&](const std::string& d) { test::write_payload(d, step); });
  }
  std::string dir(int64_t step) const { return tmp_ / CheckpointStore::dir_name(step); }
  test::TempDir tmp_{"damage"};
  CheckpointStore store_{tmp_.path(), 5};
};

TEST_F(Damaged, IntactPicksLatest) {
  EXPECT_EQ(store_.latest_valid(), dir(300));
  EXPECT_EQ(store_.list(), (std::vector<std::string>{dir(100), dir(200), dir(300)}));
}

TEST_F(Damaged, TruncatedFile) {
  fs::resize_file(dir(300) + "/adapter.safetensors", 10);
  EXPECT_NE(CheckpointStore::verify(dir(300)).find("adapter.safetensors has 10 bytes"), std::string::npos)
      << CheckpointStore::verify(dir(300));
  EXPECT_EQ(store_.latest_valid(), dir(200));
}

TEST_F(Damaged, FlippedByte) {
  test::flip_byte(dir(300) + "/adapter.safetensors", 500);
  EXPECT_EQ(CheckpointStore::verify(dir(300)), "adapter.safetensors fails its sha256 check");
  EXPECT_EQ(store_.latest_valid(), dir(200));
}

TEST_F(Damaged, MissingManifestOrFile) {
  fs::remove(dir(300) + "/MANIFEST.json");
  EXPECT_EQ(CheckpointStore::verify(dir(300)), "MANIFEST.json is missing");
  fs::remove(dir(200) + "/trainer_state.json");
  EXPECT_EQ(CheckpointStore::verify(dir(200)), "trainer_state.json is missing");
  EXPECT_EQ(store_.latest_valid(), dir(100));
}

TEST_F(Damaged, BadManifest) {
  write_file_atomically(dir(300) + "/MANIFEST.json", "{\"files\": ");
  EXPECT_NE(CheckpointStore::verify(dir(300)).find("unreadable"), std::string::npos);
  // A manifest copied from another step does not validate this one.
  fs::copy_file(dir(100) + "/MANIFEST.json", dir(200) + "/MANIFEST.json",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(CheckpointStore::verify(dir(200)), "MANIFEST.json is for step 100");
  EXPECT_EQ(store_.latest_valid(), dir(100));
  // A manifest pointing outside its folder is refused without reading the target.
  Json m = Json::parse(read_file(dir(100) + "/MANIFEST.json"));
  m["files"]["../step-000300/adapter.safetensors"] = m.at("files").at("adapter.safetensors");
  write_file_atomically(dir(100) + "/MANIFEST.json", m.dump());
  EXPECT_NE(CheckpointStore::verify(dir(100)).find("unsafe path"), std::string::npos);
  EXPECT_EQ(store_.latest_valid(), std::nullopt);
}

TEST_F(Damaged, LatestPointsAtMissingDir) {
  fs::remove_all(dir(300));
  EXPECT_EQ(store_.latest_valid(), dir(200));
  write_file_atomically(tmp_ / "LATEST", "../../etc\n");  // not a checkpoint name
  EXPECT_EQ(store_.latest_valid(), dir(200));
  write_file_atomically(tmp_ / "LATEST", "");
  EXPECT_EQ(store_.latest_valid(), dir(200));
}

// LATEST is the commit pointer: it wins over a newer directory, and without LATEST the
// newest intact directory is used.
TEST_F(Damaged, LatestFirstThenByStep) {
  write_file_atomically(tmp_ / "LATEST", "step-000100\n");
  EXPECT_EQ(store_.latest_valid(), dir(100));
  fs::remove(tmp_ / "LATEST");
  EXPECT_EQ(store_.latest_valid(), dir(300));
}

TEST_F(Damaged, LeftoverPartialIgnoredAndCleaned) {
  make_dirs(tmp_ / "step-000400.partial");
  test::write_payload(tmp_ / "step-000400.partial", 400);
  EXPECT_EQ(store_.latest_valid(), dir(300));
  EXPECT_EQ(store_.list().size(), 3u);
  store_.save(350, [](const std::string& d) { test::write_payload(d, 350); });
  EXPECT_FALSE(fs::exists(tmp_ / "step-000400.partial"));  // pruned as a crash leftover
}

TEST_F(Damaged, AllDamaged) {
  for (int64_t step : {100, 200, 300}) fs::remove(dir(step) + "/trainer_state.json");
  EXPECT_EQ(store_.latest_valid(), std::nullopt);
}

}  // namespace
}  // namespace mg
