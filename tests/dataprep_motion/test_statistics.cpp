// Statistics (docs/motion-representation.md#statistics, #checks): dataset statistics (C-19), the
// meta convention (C-20, C-21), normalization round trips (C-25), and the streaming accumulator
// against a NumPy oracle.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/statistics.h"
#include "tests/dataprep_motion/motion_fixtures.h"

namespace mg {
namespace {

std::vector<double> load(const std::string& rel) { return read_npy(test::fixture(rel)).data; }

// The group value of each of the 7 groups, checking that the group is constant.
std::vector<double> group_values(const std::vector<double>& std) {
  const auto g = FeatureLayout::for_dim(int(std.size())).group_starts();
  std::vector<double> v;
  for (int k = 0; k < FeatureLayout::kGroups; ++k) {
    for (int d = g[k]; d < g[k + 1]; ++d) EXPECT_EQ(std[d], std[g[k]]) << "dim " << d;
    v.push_back(std[g[k]]);
  }
  return v;
}

TEST(Statistics, C19_ShippedStdIsGroupConstant) {
  MG_REQUIRE_FIXTURES();
  const std::vector<double> hml = {0.0128255645, 0.0169271026, 0.153765932, 0.122243591,
                                   0.299691796,  0.0194703117, 0.355932653};
  const std::vector<double> kit = {0.0247893743, 29.3191651, 114.660647, 93.6201617,
                                   0.342470788,  29.1116229, 0.131660904};
  auto h = group_values(load("humanml3d/Std.npy"));
  auto k = group_values(load("kit/Std.npy"));
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(h[i] / hml[i], 1.0, 1e-8) << i;
    EXPECT_NEAR(k[i] / kit[i], 1.0, 1e-8) << i;
    EXPECT_GT(h[i], 0);
    EXPECT_GT(k[i], 0);
  }
}

TEST(Statistics, C20_KitMetaIsDatasetStdOver25) {
  MG_REQUIRE_FIXTURES();
  EXPECT_EQ(read_file(test::fixture("t2m_evaluator_meta/kit_mean.npy")),
            read_file(test::fixture("kit/Mean.npy")));
  FeatureStats ds;
  ds.mean = load("kit/Mean.npy");
  ds.std = load("kit/Std.npy");
  FeatureStats meta = meta_statistics(ds);
  EXPECT_EQ(meta.mean, ds.mean);
  EXPECT_EQ(meta.std, load("t2m_evaluator_meta/kit_std.npy"));  // exact, float64
}

TEST(Statistics, C21_HumanML3DMetaGroupRatios) {
  MG_REQUIRE_FIXTURES();
  auto ds = load("humanml3d/Std.npy"), meta = load("t2m_evaluator_meta/t2m_std.npy");
  const double ratios[7] = {24.919812, 25.005753, 25.121798, 0.997456, 0.997687, 0.996404, 25.252513};
  const auto g = FeatureLayout::for_dim(263).group_starts();
  for (int k = 0; k < 7; ++k)
    for (int d = g[k]; d < g[k + 1]; ++d) EXPECT_NEAR(ds[d] / meta[d], ratios[k], 1e-6) << d;
  auto m1 = load("humanml3d/Mean.npy"), m2 = load("t2m_evaluator_meta/t2m_mean.npy");
  for (int d = 0; d < 263; ++d) EXPECT_LE(std::abs(m1[d] - m2[d]), 0.0276) << d;
}

TEST(Statistics, C25_NormalizeDenormalizeRoundTrip) {
  MG_REQUIRE_FIXTURES();
  auto c = test::load_released("humanml3d", "012314");
  for (const char* which : {"humanml3d/", "t2m_evaluator_meta/t2m_"}) {
    std::string base(which);
    bool meta = base.find("t2m_") != std::string::npos;
    auto mean = load(base + (meta ? "mean.npy" : "Mean.npy"));
    auto std = load(base + (meta ? "std.npy" : "Std.npy"));
    std::vector<float> f = c.feats;
    normalize_features(f.data(), c.rows, 263, mean, std);
    EXPECT_GT(test::max_abs_diff(f.data(), c.feats.data(), int64_t(f.size())), 0.1);
    denormalize_features(f.data(), c.rows, 263, mean, std);
    EXPECT_LT(test::max_abs_diff(f.data(), c.feats.data(), int64_t(f.size())), 1e-6) << which;
  }
}

// Random clips of different lengths, one with a NaN: the accumulator against NumPy's
// population std with group averaging, computed by python3 from the same files.
TEST(Statistics, AccumulatorMatchesNumpyOracle) {
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir;
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.f, 1.f);
  const int D = 263;
  FeatureStatsAccumulator acc(D);
  std::ostringstream files;
  for (int i = 0; i < 6; ++i) {
    const int64_t rows = 5 + 37 * i;
    std::vector<float> f(size_t(rows * D));
    for (size_t k = 0; k < f.size(); ++k) f[k] = 3.f + float(k % D) * 0.01f + n(rng) * (1 + k % 7);
    if (i == 3) f[17] = std::nanf("");
    EXPECT_EQ(acc.add_clip(f.data(), rows), i != 3);
    std::string p = dir / ("clip" + std::to_string(i) + ".npy");
    write_npy_f32(p, f.data(), {rows, D});
    files << "'" << p << "',";
  }
  FeatureStats s = acc.finish();
  EXPECT_EQ(s.clips, 5);
  EXPECT_EQ(s.skipped_clips, 1);
  write_npy_f64(dir / "mean.npy", s.mean.data(), {D});
  write_npy_f64(dir / "std.npy", s.std.data(), {D});
  std::string code =
      "import numpy as np\n"
      "clips = [np.load(p) for p in [" + files.str() + "]]\n"
      "data = np.concatenate([c for c in clips if not np.isnan(c).any()]).astype(np.float64)\n"
      "mean, std = data.mean(0), data.std(0)\n"
      "g = [0, 1, 3, 4, 67, 193, 259, 263]\n"
      "for a, b in zip(g[:-1], g[1:]): std[a:b] = std[a:b].mean()\n"
      "m, s = np.load('" + dir / "mean.npy" + "'), np.load('" + dir / "std.npy" + "')\n"
      "assert np.allclose(m, mean, rtol=1e-12, atol=1e-12), abs(m - mean).max()\n"
      "assert np.allclose(s, std, rtol=1e-12, atol=0), abs(s - std).max()\n"
      "print('ok', len(data))\n";
  auto r = test::run_python(code);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok " + std::to_string(s.rows)), std::string::npos) << r.output;
}

TEST(Statistics, DegenerateInputsAreErrors) {
  FeatureStatsAccumulator empty(263);
  EXPECT_THROW(empty.finish(), Error);
  FeatureStatsAccumulator constant(263);
  std::vector<float> f(10 * 263, 1.f);
  constant.add_clip(f.data(), 10);
  EXPECT_THROW(constant.finish(), Error);  // every group has zero spread
  std::vector<double> mean(263, 0.0), std(263, 1.0);
  std[5] = 0;
  EXPECT_THROW(normalize_features(f.data(), 10, 263, mean, std), Error);
  EXPECT_THROW(normalize_features(f.data(), 10, 263, mean, std::vector<double>(251, 1.0)), Error);
  EXPECT_THROW(FeatureStatsAccumulator(100), Error);
}

TEST(Statistics, MetaDividesRootAndContactGroupsBy25) {
  FeatureStats ds;
  ds.mean.assign(251, 0.5);
  ds.std.assign(251, 50.0);
  FeatureStats m = meta_statistics(ds);
  for (int d = 0; d < 251; ++d) {
    const bool scaled = d < 4 || d >= 247;
    EXPECT_EQ(m.std[d], scaled ? 2.0 : 50.0) << d;
    EXPECT_EQ(m.mean[d], 0.5);
  }
}

}  // namespace
}  // namespace mg
