// A config file that is not one clean YAML mapping is refused, naming the file and,
// where there is one, the key: a directory, an empty file, a key or section given twice,
// a second document, bytes that are not UTF-8.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "pipeline/config/config.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

struct LoadError {
  int exit_code = 0;
  std::string text;
};

LoadError load_error(const std::string& file, const std::vector<std::string>& sets = {}) {
  try {
    load_config(file, sets);
  } catch (const Error& e) {
    return {e.exit_code(), e.what()};
  }
  return {};
}

class ConfigFile : public ::testing::Test {
 protected:
  // Writes `text` to a file of the temp dir and returns the load error.
  LoadError error_for(const std::string& text) {
    write_file_atomically(dir_ / "c.yaml", text);
    return load_error(dir_ / "c.yaml");
  }
  void expect_names(const LoadError& e, const std::vector<std::string>& parts) {
    EXPECT_EQ(e.exit_code, 2) << e.text;
    for (const auto& p : parts) EXPECT_NE(e.text.find(p), std::string::npos) << "'" << p << "' not in: " << e.text;
  }
  test::TempDir dir_{"config_file"};
};

TEST_F(ConfigFile, DirectoryIsRefused) {
  make_dirs(dir_ / "configs.d");
  expect_names(load_error(dir_ / "configs.d"), {dir_ / "configs.d", "directory"});
}

TEST_F(ConfigFile, EmptyOrCommentOnlyFileIsRefused) {
  expect_names(error_for(""), {"c.yaml", "empty"});
  expect_names(error_for("# nothing but a comment\n\n"), {"c.yaml", "empty"});
}

TEST_F(ConfigFile, DuplicateKeyNamesKeyAndLines) {
  expect_names(error_for("run:\n  seed: 1\n  name: x\n  seed: 2\n"), {"c.yaml", "run.seed", "twice", "lines 2 and 4"});
}

TEST_F(ConfigFile, RepeatedSectionNamesSection) {
  expect_names(error_for("run:\n  seed: 1\ndata:\n  mirror: true\nrun:\n  name: x\n"),
               {"c.yaml", "run", "section given twice", "lines 1 and 5"});
}

TEST_F(ConfigFile, SecondDocumentIsRefused) {
  expect_names(error_for("run:\n  seed: 1\n---\nrun:\n  seed: 2\n"), {"c.yaml", "second YAML document", "line 4"});
  expect_names(error_for("run:\n  seed: 1\n---\n"), {"c.yaml", "second YAML document"});
  // One document with an explicit start marker is fine.
  write_file_atomically(dir_ / "one.yaml", "---\nrun:\n  seed: 3\n");
  EXPECT_EQ(load_config(dir_ / "one.yaml").run.seed, 3);
}

TEST_F(ConfigFile, NonUtf8ValueNamesKeyAndPosition) {
  expect_names(error_for("run:\n  name: \"caf\xe9\"\n"), {"c.yaml", "run.name", "0xe9", "line 2", "UTF-8"});
  expect_names(error_for("# caf\xff\nrun:\n  name: x\n"), {"c.yaml", "0xff", "line 1"});
  write_file_atomically(dir_ / "ok.yaml", "run:\n  name: \"caf\xc3\xa9\"\n");
  EXPECT_EQ(load_config(dir_ / "ok.yaml").run.name, "caf\xc3\xa9");
  expect_names(load_error(dir_ / "ok.yaml", {"run.name=\xc0\xaf"}), {"--set run.name", "UTF-8"});
}

}  // namespace
}  // namespace mg
