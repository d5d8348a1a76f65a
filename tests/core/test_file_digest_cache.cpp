// FileDigestCache: a file is read at most once while its state is unchanged, any change
// of content, identity or timestamps is noticed, a fresh file is not trusted within its
// timestamp granularity, and the cache file survives processes and damage.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_digest_cache.h"
#include "core/json.h"
#include "core/sha256.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// Sets the modification time `seconds_ago` into the past, as for an input that has
// not been touched for a while (the cache does not trust a file changed moments ago).
void age(const std::string& path, int seconds_ago = 60) {
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  timespec times[2] = {st.st_atim, st.st_mtim};
  times[1].tv_sec -= seconds_ago;
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

class DigestCacheTest : public ::testing::Test {
 protected:
  void SetUp() override { FileDigestCache::process().reset(); }
  void TearDown() override { FileDigestCache::process().reset(); }
  FileDigestCache& cache() { return FileDigestCache::process(); }
  test::TempDir dir_{"digest"};
};

TEST_F(DigestCacheTest, AFileIsReadOnceWhileUnchanged) {
  const std::string f = dir_ / "motions.h5";
  write_file_atomically(f, std::string(100000, 'x'));
  age(f);
  const std::string want = sha256_file(f);
  EXPECT_EQ(cache().sha256(f), want);
  EXPECT_EQ(cached_sha256_file(f), want);
  EXPECT_EQ(cached_sha256_file(dir_.path() + "/./motions.h5"), want);  // another spelling
  EXPECT_EQ(cache().files_hashed(), 1);
}

TEST_F(DigestCacheTest, ChangedContentSizeOrIdentityIsHashedAgain) {
  const std::string f = dir_ / "in.bin";
  write_file_atomically(f, "aaaa");
  age(f, 60);
  const std::string first = cache().sha256(f);
  // Rewritten in place, same size, mtime set back to a different old time.
  { std::FILE* out = std::fopen(f.c_str(), "r+b"); std::fputs("bbbb", out); std::fclose(out); }
  age(f, 120);
  EXPECT_NE(cache().sha256(f), first);
  EXPECT_EQ(cache().files_hashed(), 2);
  // Replaced by another file (new inode) with the same size and mtime.
  const std::string g = dir_ / "other.bin";
  write_file_atomically(g, "cccc");
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  timespec times[2] = {st.st_atim, st.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, g.c_str(), times, 0), 0);
  ASSERT_EQ(std::rename(g.c_str(), f.c_str()), 0);
  EXPECT_EQ(cache().sha256(f), sha256_hex("cccc"));
  EXPECT_EQ(cache().files_hashed(), 3);
}

TEST_F(DigestCacheTest, AFreshlyWrittenFileIsNotTrustedYet) {
  // Written now: a second write within the same timestamp tick would keep the mtime, so
  // the digest is not reused until the file is older than the racy window.
  const std::string f = dir_ / "fresh.bin";
  write_file_atomically(f, "one");
  cache().sha256(f);
  cache().sha256(f);
  EXPECT_EQ(cache().files_hashed(), 2);
  age(f);
  cache().sha256(f);
  cache().sha256(f);
  EXPECT_EQ(cache().files_hashed(), 3);
  FileState s;
  ASSERT_TRUE(stat_file(f, s));
  s.mtime_ns = 1700000000000000000;  // whole seconds: a coarse file system
  EXPECT_EQ(FileDigestCache::racy_window_ns(s), 2000000000);
  s.mtime_ns += 123456789;
  EXPECT_EQ(FileDigestCache::racy_window_ns(s), 100000000);
}

TEST_F(DigestCacheTest, PersistsAcrossRunsAndSurvivesADamagedCacheFile) {
  const std::string f = dir_ / "data.bin", store = dir_ / ".stamps/hash-cache.json";
  write_file_atomically(f, std::string(5000, 'd'));
  age(f);
  cache().persist_in(store);
  const std::string digest = cache().sha256(f);
  cache().save();
  ASSERT_TRUE(std::filesystem::exists(store));
  EXPECT_TRUE(test::partial_leftovers(store).empty());

  cache().reset();  // a new process
  cache().persist_in(store);
  EXPECT_EQ(cache().sha256(f), digest);
  EXPECT_EQ(cache().files_hashed(), 0);

  for (const std::string& damage : {std::string("{\"format\": \"motiongpt.hash-cache\", \"ver"),
                                   std::string("\xff\xfe garbage"), std::string("[]"),
                                   std::string("{\"format\":\"motiongpt.hash-cache\",\"version\":1,"
                                               "\"files\":{\"x\":{\"state\":\"1 2\",\"hashed_at_ns\":1,"
                                               "\"sha256\":\"ab\"}}}")}) {
    write_file_atomically(store, damage);
    cache().reset();
    cache().persist_in(store);  // a warning, not an error
    EXPECT_EQ(cache().sha256(f), digest);
    EXPECT_EQ(cache().files_hashed(), 1) << damage;
    cache().save();  // replaced by a sound one
    EXPECT_NO_THROW(Json::parse(read_file(store)));
  }
}

TEST_F(DigestCacheTest, SavedEntriesAreThoseStillValid) {
  const std::string a = dir_ / "a.bin", b = dir_ / "b.bin", store = dir_ / "cache.json";
  write_file_atomically(a, "a");
  write_file_atomically(b, "b");
  age(a);
  age(b);
  cache().persist_in(store);
  cache().sha256(a);
  cache().sha256(b);
  std::filesystem::remove(b);
  cache().save();
  const Json saved = Json::parse(read_file(store));
  EXPECT_EQ(saved.at("files").size(), 1u);
  EXPECT_TRUE(saved.at("files").contains(std::filesystem::absolute(a).lexically_normal().string()));
}

TEST_F(DigestCacheTest, UnreadableFileIsAnErrorNamingIt) {
  try {
    cache().sha256(dir_ / "nope.bin");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), kExitBadInput);
    EXPECT_NE(std::string(e.what()).find("nope.bin"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mg
