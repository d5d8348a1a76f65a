// Metrics against independent values: scipy's sqrtm FID (the reference's own method),
// numpy distances, hand-built R-Precision and pose-consistency cases.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "core/error.h"

#include "tests/common/test_env.h"
#include "trainer/evaluator/metrics.h"
#include "trainer/evaluate/pose_consistency.h"

namespace mg {
namespace {

std::string py_matrix(const torch::Tensor& t) {
  auto c = t.to(torch::kFloat64).contiguous();
  std::ostringstream s;
  s.precision(17);
  s << "np.array([";
  for (int64_t i = 0; i < c.size(0); ++i) {
    s << "[";
    for (int64_t j = 0; j < c.size(1); ++j) s << c[i][j].item<double>() << ",";
    s << "],";
  }
  s << "])";
  return s.str();
}

double python_number(const std::string& code) {
  auto r = test::run_python("import numpy as np\nfrom scipy import linalg\n" + code);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return std::stod(r.output);
}

TEST(Metrics, FidMatchesScipySqrtm) {
  MG_REQUIRE_PYTHON("numpy,scipy");
  torch::manual_seed(3);
  auto a = torch::randn({60, 6}, torch::kFloat64);
  auto b = torch::randn({45, 6}, torch::kFloat64) * 1.3 + 0.4;
  const double ours = frechet_distance(a, b);
  const double ref = python_number(
      "a=" + py_matrix(a) + "\nb=" + py_matrix(b) +
      "\nm1,m2=a.mean(0),b.mean(0)\ns1,s2=np.cov(a,rowvar=False),np.cov(b,rowvar=False)\n"
      "cm,_=linalg.sqrtm(s1.dot(s2),disp=False)\nd=m1-m2\n"
      "print(repr(float(d.dot(d)+np.trace(s1)+np.trace(s2)-2*np.trace(cm.real))))\n");
  EXPECT_NEAR(ours, ref, 1e-9 * std::max(1.0, std::abs(ref)));
  EXPECT_NEAR(frechet_distance(a, a), 0.0, 1e-9);
  EXPECT_GT(ours, 0.1);
}

TEST(Metrics, DistanceMatrixMatchesNumpy) {
  MG_REQUIRE_PYTHON("numpy,scipy");
  torch::manual_seed(4);
  auto t = torch::randn({5, 4}, torch::kFloat64), m = torch::randn({5, 4}, torch::kFloat64);
  auto d = euclidean_distance_matrix(t, m);
  const double ref = python_number("t=" + py_matrix(t) + "\nm=" + py_matrix(m) +
                                   "\nD=np.sqrt(((t[:,None,:]-m[None,:,:])**2).sum(-1))\n"
                                   "print(repr(float(D[1,3]+10*D[4,0]+np.trace(D))))\n");
  EXPECT_NEAR(d[1][3].item<double>() + 10 * d[4][0].item<double>() + matching_distance_sum(d), ref, 1e-10);
}

// Four items on a line; each row's rank of its own motion is derived by hand:
// row 0 (t=0):  d = 0, 24, 20.5, 26   -> own rank 1
// row 1 (t=10): d = 10, 14, 10.5, 16  -> own (14) rank 3
// row 2 (t=20): d = 20, 4, 0.5, 6     -> own rank 1
// row 3 (t=30): d = 30, 6, 9.5, 4     -> own rank 1
TEST(Metrics, RPrecisionHandBuilt) {
  auto text = torch::tensor({0.0, 10.0, 20.0, 30.0}, torch::kFloat64).unsqueeze(1);
  auto motion = torch::tensor({0.0, 24.0, 20.5, 26.0}, torch::kFloat64).unsqueeze(1);
  auto hits = r_precision_hits(euclidean_distance_matrix(text, motion), 3);
  EXPECT_EQ(hits, (std::vector<int64_t>{3, 3, 4}));
}

TEST(Metrics, DiversityAndPairsMatchNumpy) {
  MG_REQUIRE_PYTHON("numpy,scipy");
  torch::manual_seed(5);
  auto e = torch::randn({40, 3}, torch::kFloat64);
  auto ia = sample_without_replacement(40, 12, 1), ib = sample_without_replacement(40, 12, 2);
  std::ostringstream s;
  for (size_t i = 0; i < ia.size(); ++i) s << (i ? "," : "") << ia[i];
  std::string la = s.str();
  s.str("");
  for (size_t i = 0; i < ib.size(); ++i) s << (i ? "," : "") << ib[i];
  const double ref = python_number("e=" + py_matrix(e) + "\nia=[" + la + "]\nib=[" + s.str() +
                                   "]\nprint(repr(float(np.linalg.norm(e[ia]-e[ib],axis=1).mean())))\n");
  EXPECT_NEAR(mean_pair_distance(e, ia, ib), ref, 1e-12);
  // Draws are distinct and reproducible.
  std::set<int64_t> uniq(ia.begin(), ia.end());
  EXPECT_EQ(uniq.size(), ia.size());
  EXPECT_EQ(ia, sample_without_replacement(40, 12, 1));
  EXPECT_GT(diversity(e, 300, 7), 0.5);  // N <= 300: 100 pairs... capped at N = 40
}

TEST(Metrics, MeanIntervalPopulationStd) {
  auto r = mean_interval({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(r.mean, 2.0);
  EXPECT_NEAR(r.interval, 1.96 * std::sqrt(2.0 / 3.0) / std::sqrt(3.0), 1e-15);
}

TEST(Metrics, MultimodalityZeroForIdenticalGenerations) {
  auto e = torch::ones({3, 12, 4}, torch::kFloat64);
  EXPECT_DOUBLE_EQ(multimodality(e, 10, 1), 0.0);
  e[1][5] = torch::full({4}, 3.0, torch::kFloat64);
  EXPECT_GE(multimodality(e, 12, 1), 0.0);
  EXPECT_THROW(multimodality(e.narrow(1, 0, 5), 10, 1), Error);
}

std::vector<float> ramp(int64_t frames, int dim, float offset) {
  std::vector<float> v(size_t(frames * dim));
  for (int64_t f = 0; f < frames; ++f)
    for (int d = 0; d < dim; ++d) v[size_t(f * dim + d)] = float(f * f) * 0.01f + d + offset;
  return v;
}

TEST(PoseConsistency, HandComputedCases) {
  const int dim = 4;
  auto gt = ramp(16, dim, 0), gen = ramp(16, dim, 0.5f);
  FeatureSeq g{gt.data(), 16, dim}, y{gen.data(), 16, dim};
  // A constant offset of 0.5 in 4 dims: |.| = 1 on every frame; velocities equal.
  EXPECT_NEAR(initial_pose_error(y, g).recon, 1.0, 1e-6);
  EXPECT_NEAR(initial_pose_error(y, g).vel, 0.0, 1e-6);
  EXPECT_NEAR(last_pose_error(y, g).recon, 1.0, 1e-6);
  // Key: the generated motion is the GT shifted by one code; the search finds it.
  std::vector<float> shifted(gt.begin() + 4 * dim, gt.end());
  FeatureSeq s{shifted.data(), 12, dim};
  PoseError k = key_pose_error(s, g, {1, 2});
  EXPECT_NEAR(k.recon, 0.0, 1e-6);
  EXPECT_NEAR(k.vel, 0.0, 1e-6);
  EXPECT_GT(initial_pose_error(s, g).recon, 0.1);
  EXPECT_THROW(key_pose_error(s, g, {4}), Error);  // frames 16..19 do not exist
  FeatureSeq tiny{gt.data(), 3, dim};
  EXPECT_THROW(initial_pose_error(tiny, g), Error);
}

// predict: the given prefix and the generated part, window by window, a generated motion
// shorter than the truth holding its last window.
TEST(PoseConsistency, PrefixAndContinuationByHand) {
  const int dim = 4;
  auto gt = ramp(16, dim, 0);                      // 4 windows
  std::vector<float> gen(gt.begin(), gt.begin() + 8 * dim);  // its first 2 windows exactly
  FeatureSeq g{gt.data(), 16, dim}, y{gen.data(), 8, dim};
  EXPECT_NEAR(prefix_pose_error(y, g, 2).recon, 0.0, 1e-6);
  // Windows 2 and 3 of the truth against generated window 1 (frames 4..7): frame f + 4k
  // against frame f, each dim apart by 0.01 ((f + 4k)^2 - f^2).
  double expect = 0;
  for (int k : {1, 2})
    for (int u = 0; u < 4; ++u) {
      const double f = 4 + u, d = 0.01 * ((f + 4 * k) * (f + 4 * k) - f * f);
      expect += 2 * d / 8;  // |.| over 4 equal dims = 2 d; mean over 2 windows x 4 frames
    }
  EXPECT_NEAR(continuation_pose_error(y, g, 2).recon, expect, 1e-4);
  EXPECT_NEAR(continuation_pose_error(g, g, 2).recon, 0.0, 1e-6);
  // The whole truth given: its last window alone.
  EXPECT_NEAR(continuation_pose_error(y, g, 4).recon, continuation_pose_error(y, g, 3).recon, 1e-9);
  EXPECT_THROW(prefix_pose_error(y, g, 5), Error);
  EXPECT_THROW(continuation_pose_error(y, g, 0), Error);
}

}  // namespace
}  // namespace mg
