// Checks C-01 ... C-03 of docs/motion-representation.md#checks through the .npy reader.
#include <gtest/gtest.h>

#include <cmath>

#include "core/atomic_file.h"
#include "core/sha256.h"
#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

struct NpyFixture {
  const char* path;
  int64_t bytes;
  const char* sha256;
  std::vector<int64_t> shape;
  const char* dtype;
};

// fixtures/PROVENANCE.md, the .npy rows.
const std::vector<NpyFixture>& npy_fixtures() {
  static const std::vector<NpyFixture> f = {
      {"humanml3d/new_joint_vecs/012314.npy", 178968, "6e6fc0204ea9e48abdf94f84e8be22b19a1f1e955c7b98e025b1d702f6fe96a0", {170, 263}, "<f4"},
      {"humanml3d/new_joints/012314.npy", 45008, "739df5e2e025d21ae5ce01ea7e0a8d3038448a46e88865d95a638e6242ee8b6b", {170, 22, 3}, "<f4"},
      {"humanml3d/Mean.npy", 1180, "26e136555dab04c94a129d446c26e6b9939cbf045fbf77bcf5462c1fb5a2001c", {263}, "<f4"},
      {"humanml3d/Std.npy", 1180, "6565a65ed9b31e23c328829a309e1c482be8b85fd23b43d65451a9b19a917f40", {263}, "<f4"},
      {"humanml3d_early_2022/new_joint_vecs/000000.npy", 244192, "3e915da6ff5f8bc4ce26474823048e0cab9734184504618f750598f32f770d3a", {116, 263}, "<f8"},
      {"humanml3d_early_2022/new_joints/000000.npy", 30752, "97eef85b5ede8aef0bf953df885bb4a967146d5fdb0091dad1ba49fcd326dcc4", {116, 22, 3}, "<f4"},
      {"kit/Mean.npy", 2136, "9e23fac51db2215ab5666324226be48f27efd6a6e7b22ebd17c28e0f056a7c22", {251}, "<f8"},
      {"kit/Std.npy", 2136, "d370201d449fcafa106684f8de9aa688399b27db5e363295829085674e713145", {251}, "<f8"},
      {"momask/000612.npy", 418824, "85e5a8081278a0e31488eaa29386940b9e4b739fb401042f7ad883afb475ab10", {199, 263}, "<f8"},
      {"skeleton/000021_frame0_smplh52_joints.npy", 1376, "1135347d7cb6e974e3d8fa307597e4207672c37aba9b1cb6578e3d681e25975f", {52, 3}, "<f8"},
      {"t2m_evaluator_meta/t2m_mean.npy", 2232, "0bdb5ba69a3a9e34d71990db15bc535ebc024c8d95ddb5574196f96058faa7d3", {263}, "<f8"},
      {"t2m_evaluator_meta/t2m_std.npy", 2232, "6a5f7d60301c9465972fc225f8ad0ee8f957e7720431189123eb6d15873a9557", {263}, "<f8"},
      {"t2m_evaluator_meta/kit_mean.npy", 2136, "9e23fac51db2215ab5666324226be48f27efd6a6e7b22ebd17c28e0f056a7c22", {251}, "<f8"},
      {"t2m_evaluator_meta/kit_std.npy", 2136, "296a60656cea07e65ee64512d73d47c0412df0698b35194116330661be32fa90", {251}, "<f8"},
  };
  return f;
}

TEST(NpyFixtures, C01_ChecksumsHeadersShapes) {
  MG_REQUIRE_FIXTURES();
  for (const auto& f : npy_fixtures()) {
    const std::string p = test::fixture(f.path);
    EXPECT_EQ(int64_t(read_file(p).size()), f.bytes) << f.path;
    EXPECT_EQ(sha256_file(p), f.sha256) << f.path;
    NpyHeader h = read_npy_header(p);
    EXPECT_EQ(h.major, 1) << f.path;
    EXPECT_EQ(h.minor, 0);
    EXPECT_EQ(h.data_offset, 128) << f.path;
    EXPECT_FALSE(h.fortran_order);
    EXPECT_EQ(h.shape, f.shape) << f.path;
    EXPECT_EQ(h.dtype, f.dtype) << f.path;
  }
}

TEST(NpyFixtures, C01_Float64FeaturesAreFloat32Exact) {
  MG_REQUIRE_FIXTURES();
  for (const char* rel : {"humanml3d_early_2022/new_joint_vecs/000000.npy", "momask/000612.npy"}) {
    NpyArray a = read_npy(test::fixture(rel));
    std::vector<float> f = read_npy_f32(test::fixture(rel));
    ASSERT_EQ(a.data.size(), f.size());
    for (size_t i = 0; i < f.size(); ++i) ASSERT_EQ(double(f[i]), a.data[i]) << rel << " " << i;
  }
}

TEST(NpyFixtures, C02_GoldenFeatureValues) {
  MG_REQUIRE_FIXTURES();
  std::vector<int64_t> shape;
  auto f = read_npy_f32(test::fixture("humanml3d/new_joint_vecs/012314.npy"), &shape);
  ASSERT_EQ(shape, (std::vector<int64_t>{170, 263}));
  const double row0[4] = {0.10637326, -0.0020943035, 0.0016202817, 0.8369993};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f[i], row0[i], 1e-7);
  double sum = 0;
  for (float v : f) sum += v;
  EXPECT_NEAR(sum / 7479.562804832309, 1.0, 1e-6);
}

TEST(NpyFixtures, C03_GoldenJointValues) {
  MG_REQUIRE_FIXTURES();
  auto j = read_npy_f32(test::fixture("humanml3d/new_joints/012314.npy"));
  EXPECT_EQ(j[0], 0.f);
  EXPECT_EQ(j[2], 0.f);
  EXPECT_NEAR(j[1], 0.8369993, 1e-7);
  size_t argmin = 1;
  double sum = 0;
  for (size_t i = 0; i < j.size(); ++i) {
    sum += j[i];
    if (i % 3 == 1 && j[i] < j[argmin]) argmin = i;
  }
  EXPECT_EQ(j[argmin], 0.f);
  EXPECT_EQ(argmin / 3, size_t(140 * 22 + 11));  // frame 140, joint 11
  EXPECT_NEAR(sum / 6716.71636578266, 1.0, 1e-6);
}

}  // namespace
}  // namespace mg
