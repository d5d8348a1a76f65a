// The dependency direction of docs/architecture.md#layering, checked on the sources:
// pipeline -> trainer -> {checkpoints, dataprep} -> core. A file may include its own
// library and the libraries below it, never one above or beside it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "tests/common/test_env.h"

namespace mg {
namespace {

const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> kAllowed = {
      {"core", {"core"}},
      {"dataprep", {"dataprep", "core"}},
      {"checkpoints", {"checkpoints", "core"}},
      {"trainer", {"trainer", "checkpoints", "dataprep", "core"}},
      {"pipeline", {"pipeline", "trainer", "checkpoints", "dataprep", "core"}}};
  return kAllowed;
}

TEST(Layering, IncludesPointDownOnly) {
  namespace fs = std::filesystem;
  const std::regex include(R"re(^\s*#\s*include\s*"([a-z_]+)/)re");
  int64_t files = 0, includes = 0;
  for (const auto& [library, may_use] : allowed()) {
    const fs::path root = fs::path(test::source_dir()) / library;
    ASSERT_TRUE(fs::is_directory(root)) << root;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      ++files;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (!std::regex_search(line, m, include) || !allowed().count(m[1])) continue;
        ++includes;
        EXPECT_TRUE(may_use.count(m[1])) << entry.path().string() << ":" << n << ": " << library
                                         << " includes " << m[1] << "/ (" << line << ")";
      }
    }
  }
  EXPECT_GT(files, 300);     // the scan saw the tree
  EXPECT_GT(includes, 500);
}

// libtorch stays in trainer/ and above: core/, dataprep/ and checkpoints/ build without it.
TEST(Layering, OnlyTrainerAndAboveIncludeTorch) {
  namespace fs = std::filesystem;
  for (const char* library : {"core", "dataprep", "checkpoints"}) {
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(test::source_dir()) / library)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n)
        EXPECT_EQ(line.find("#include <torch/"), std::string::npos) << entry.path().string() << ":" << n;
    }
  }
}

// One definition per type name: two headers that define the same name in namespace mg
// (an enum FileState here, a struct FileState there) are an ODR violation the linker does
// not report; a build with -flto -Wodr does (docs/architecture.md#layering). Headers
// define their namespace-scope types at the start of a line; a forward declaration (no
// brace, ends with ';') does not count. Types local to a .cpp live in anonymous namespaces.
TEST(Layering, NoTypeNameIsDefinedInTwoHeaders) {
  namespace fs = std::filesystem;
  const std::regex definition(R"re(^(?:enum class|enum|class|struct|union) ([A-Za-z_][A-Za-z0-9_]*)\b(?:[^;]*|.*\{.*)$)re");
  std::map<std::string, std::string> where;
  int64_t types = 0;
  for (const auto& [library, may_use] : allowed()) {
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(test::source_dir()) / library)) {
      if (!entry.is_regular_file() || entry.path().extension() != ".h") continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (!std::regex_match(line, m, definition)) continue;
        ++types;
        const std::string here = entry.path().string() + ":" + std::to_string(n);
        auto [it, fresh] = where.emplace(m[1], here);
        EXPECT_TRUE(fresh) << "type " << m[1] << " defined at " << it->second << " and at " << here;
      }
    }
  }
  EXPECT_GT(types, 200);  // the scan saw the headers
}

}  // namespace
}  // namespace mg
