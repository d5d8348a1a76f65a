#include <gtest/gtest.h>

#include <fstream>

#include "core/sha256.h"
#include "tests/common/test_env.h"

namespace mg {

// FIPS 180-4 / NIST example vectors.
TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, StreamingEqualsOneShot) {
  std::string data(100000, '\0');
  for (size_t i = 0; i < data.size(); ++i) data[i] = char(i * 31 + 7);
  Sha256 h;
  for (size_t i = 0; i < data.size(); i += 77) h.update(data.data() + i, std::min<size_t>(77, data.size() - i));
  EXPECT_EQ(h.hex(), sha256_hex(data));
}

// The fixture's checksum as listed in the fixtures' PROVENANCE.md (check C-01,
// docs/motion-representation.md#checks).
TEST(Sha256, FixtureFile) {
  MG_REQUIRE_FIXTURES();
  EXPECT_EQ(sha256_file(test::fixture("humanml3d/new_joint_vecs/012314.npy")),
            "6e6fc0204ea9e48abdf94f84e8be22b19a1f1e955c7b98e025b1d702f6fe96a0");
}

}  // namespace mg
