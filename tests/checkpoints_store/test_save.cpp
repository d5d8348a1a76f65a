// The save protocol's visible results: directory names, MANIFEST.json checked against
// sha256sum, LATEST, retention, re-saving a step, and a failing writer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "checkpoints/store/checkpoint_store.h"
#include "checkpoints/store/install_dir.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "tests/checkpoints_store/store_test_util.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

TEST(CheckpointStore, Names) {
  EXPECT_EQ(CheckpointStore::dir_name(100), "step-000100");
  EXPECT_EQ(CheckpointStore::dir_name(0), "step-000000");
  EXPECT_EQ(CheckpointStore::dir_name(12345678), "step-12345678");
  EXPECT_EQ(CheckpointStore::step_of("step-000100"), 100);
  EXPECT_EQ(CheckpointStore::step_of("/runs/x/checkpoints/step-000100"), 100);
  EXPECT_EQ(CheckpointStore::step_of("/runs/x/checkpoints/step-000100/"), 100);
  EXPECT_EQ(CheckpointStore::step_of("step-12345678"), 12345678);
  EXPECT_EQ(CheckpointStore::step_of("step-000100.partial"), -1);
  EXPECT_EQ(CheckpointStore::step_of("step-"), -1);
  EXPECT_EQ(CheckpointStore::step_of("step--1"), -1);
  EXPECT_EQ(CheckpointStore::step_of("LATEST"), -1);
  EXPECT_EQ(CheckpointStore::step_of("step-99999999999999999999"), -1);  // > int64
}

TEST(CheckpointStore, SaveWritesManifestAndLatest) {
  test::TempDir tmp("store");
  CheckpointStore store(tmp / "ckpt", 3);
  std::string dir = store.save(100, [](const std::string& d) {
    test::write_payload(d, 100);
    fs::create_directory(d + "/sub");
    std::ofstream(d + "/sub/rng.bin") << "rng";
  });
  EXPECT_EQ(dir, tmp / "ckpt/step-000100");
  EXPECT_FALSE(fs::exists(dir + ".partial"));
  EXPECT_EQ(read_file(tmp / "ckpt/LATEST"), "step-000100\n");
  Json m = Json::parse(read_file(dir + "/MANIFEST.json"));
  EXPECT_EQ(m.at("step").as_int(), 100);
  const Json& files = m.at("files");
  EXPECT_EQ(files.size(), 3u);
  for (const char* rel : {"adapter.safetensors", "trainer_state.json", "sub/rng.bin"}) {
    const std::string path = dir + "/" + rel;
    EXPECT_EQ(files.at(rel).at("bytes").as_int(), int64_t(fs::file_size(path))) << rel;
    auto r = test::run_command("sha256sum " + path);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files.at(rel).at("sha256").as_string(), r.output.substr(0, 64)) << rel;
  }
  EXPECT_EQ(CheckpointStore::verify(dir), "");
  EXPECT_EQ(store.latest_valid(), dir);
}

TEST(CheckpointStore, ListIsNumericAndPruneKeepsLast) {
  test::TempDir tmp("store");
  CheckpointStore store(tmp.path(), 2);
  for (int64_t step : {5, 100, 999999, 1000000})
    store.save(step, [&](const std::string& d) { test::write_payload(d, step); });
  EXPECT_EQ(store.list(), (std::vector<std::string>{tmp / "step-999999", tmp / "step-1000000"}));
  EXPECT_EQ(store.latest_valid(), tmp / "step-1000000");

  CheckpointStore all(tmp.path(), 0);  // keep everything
  for (int64_t step : {1, 2, 3}) all.save(step, [&](const std::string& d) { test::write_payload(d, step); });
  EXPECT_EQ(all.list().size(), 5u);
}

// Saving an older step than the newest on disk (resumed from a fallback) never prunes
// the checkpoint just written, even when it is outside the newest keep_last.
TEST(CheckpointStore, PruneNeverDeletesTheNewOne) {
  test::TempDir tmp("store");
  CheckpointStore store(tmp.path(), 1);
  store.save(300, [](const std::string& d) { test::write_payload(d, 300); });
  test::flip_byte(tmp / "step-000300/adapter.safetensors", 3);
  store.save(200, [](const std::string& d) { test::write_payload(d, 200); });
  EXPECT_TRUE(fs::exists(tmp / "step-000200"));
  EXPECT_EQ(store.latest_valid(), tmp / "step-000200");
}

TEST(CheckpointStore, ResavingAStepReplacesIt) {
  test::TempDir tmp("store");
  CheckpointStore store(tmp.path(), 3);
  store.save(100, [](const std::string& d) { std::ofstream(d + "/a") << "old"; std::ofstream(d + "/b") << "x"; });
  store.save(100, [](const std::string& d) { std::ofstream(d + "/a") << "new"; });
  EXPECT_EQ(read_file(tmp / "step-000100/a"), "new");
  EXPECT_FALSE(fs::exists(tmp / "step-000100/b"));
  EXPECT_EQ(CheckpointStore::verify(tmp / "step-000100"), "");
  EXPECT_EQ(store.list().size(), 1u);
  for (const auto& e : fs::directory_iterator(tmp.path()))  // nothing left aside
    EXPECT_TRUE(e.path().filename() == "step-000100" || e.path().filename() == "LATEST") << e.path();
}

// The rename-aside path used where RENAME_EXCHANGE is unavailable.
TEST(CheckpointStore, InstallWithoutExchange) {
  test::TempDir tmp("store");
  make_dirs(tmp / "step-000100");
  std::ofstream(tmp / "step-000100/a") << "old";
  make_dirs(tmp / "step-000100.partial");
  std::ofstream(tmp / "step-000100.partial/a") << "new";
  install_checkpoint_dir(tmp / "step-000100.partial", tmp / "step-000100", tmp.path(), false);
  EXPECT_EQ(read_file(tmp / "step-000100/a"), "new");
  EXPECT_FALSE(fs::exists(tmp / "step-000100.partial"));
  EXPECT_FALSE(fs::exists(tmp / "step-000100.stale"));
  // And the plain case: no checkpoint of that name yet.
  make_dirs(tmp / "step-000200.partial");
  install_checkpoint_dir(tmp / "step-000200.partial", tmp / "step-000200", tmp.path(), false);
  EXPECT_TRUE(fs::is_directory(tmp / "step-000200"));
}

TEST(CheckpointStore, FailingWriterLeavesNothing) {
  test::TempDir tmp("store");
  CheckpointStore store(tmp.path(), 3);
  store.save(100, [](const std::string& d) { test::write_payload(d, 100); });
  EXPECT_THROW(store.save(200, [](const std::string& d) {
                 test::write_payload(d, 200);
                 throw bad_input("disk full (simulated)");
               }),
               Error);
  EXPECT_FALSE(fs::exists(tmp / "step-000200.partial"));
  EXPECT_FALSE(fs::exists(tmp / "step-000200"));
  EXPECT_EQ(read_file(tmp / "LATEST"), "step-000100\n");
  // The writer may not create the manifest itself, nor symlinks.
  EXPECT_THROW(store.save(300, [](const std::string& d) { std::ofstream(d + "/MANIFEST.json") << "{}"; }), Error);
  EXPECT_THROW(store.save(300, [](const std::string& d) { fs::create_symlink("/etc/passwd", d + "/l"); }), Error);
  EXPECT_EQ(store.latest_valid(), tmp / "step-000100");
}

TEST(CheckpointStore, EmptyOrMissingRoot) {
  test::TempDir tmp("store");
  CheckpointStore store(tmp / "never-created", 2);
  EXPECT_TRUE(store.list().empty());
  EXPECT_EQ(store.latest_valid(), std::nullopt);
}

}  // namespace
}  // namespace mg
