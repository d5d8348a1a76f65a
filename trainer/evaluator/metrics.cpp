#include "trainer/evaluator/metrics.h"

#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/random.h"

namespace mg {
namespace {

torch::Tensor f64(const torch::Tensor& t) { return t.to(torch::kCPU, torch::kFloat64).contiguous(); }

void check_2d(const torch::Tensor& t, const char* what) {
  if (t.dim() != 2) throw internal_error(std::string(what) + ": expected a 2-D embedding matrix");
}

// Symmetric PSD square root by eigendecomposition (negative eigenvalues clamped).
torch::Tensor sqrt_psd(const torch::Tensor& s) {
  auto [evals, evecs] = torch::linalg::eigh(s, "L");
  return evecs.matmul(torch::diag(evals.clamp_min(0).sqrt())).matmul(evecs.t());
}

}  // namespace

torch::Tensor euclidean_distance_matrix(const torch::Tensor& text, const torch::Tensor& motion) {
  check_2d(text, "distance matrix");
  check_2d(motion, "distance matrix");
  auto t = f64(text), m = f64(motion);
  auto d2 = t.pow(2).sum(1, true) - 2 * t.matmul(m.t()) + m.pow(2).sum(1).unsqueeze(0);
  return d2.clamp_min(0).sqrt();
}

std::vector<int64_t> r_precision_hits(const torch::Tensor& dist, int top_k) {
  const int64_t b = dist.size(0);
  auto order = torch::argsort(dist, /*dim=*/1, /*descending=*/false);
  auto own = torch::arange(b, torch::kLong).unsqueeze(1);
  auto match = order.eq(own);     // (B,B): position where column i sits in row i
  std::vector<int64_t> hits(size_t(top_k), 0);
  for (int k = 1; k <= top_k; ++k)
    hits[size_t(k - 1)] = match.narrow(1, 0, std::min<int64_t>(k, b)).any(/*dim=*/1).sum().item().toLong();
  return hits;
}

double matching_distance_sum(const torch::Tensor& dist) { return f64(dist).diagonal().sum().item<double>(); }

double frechet_distance(const torch::Tensor& a_in, const torch::Tensor& b_in) {
  check_2d(a_in, "FID");
  check_2d(b_in, "FID");
  if (a_in.size(0) < 2 || b_in.size(0) < 2)
    throw bad_input("FID needs at least 2 embeddings on each side");
  auto a = f64(a_in), b = f64(b_in);
  auto mu1 = a.mean(0), mu2 = b.mean(0);
  auto cov = [](const torch::Tensor& x, const torch::Tensor& mu) {
    auto c = x - mu;
    return c.t().matmul(c) / double(x.size(0) - 1);
  };
  auto s1 = cov(a, mu1), s2 = cov(b, mu2);
  auto r = sqrt_psd(s1);
  auto inner = r.matmul(s2).matmul(r);
  inner = (inner + inner.t()) / 2;  // symmetric up to rounding
  auto evals = torch::linalg::eigvalsh(inner, "L");
  const double tr_sqrt = evals.clamp_min(0).sqrt().sum().item<double>();
  return (mu1 - mu2).pow(2).sum().item<double>() + s1.trace().item<double>() +
         s2.trace().item<double>() - 2 * tr_sqrt;
}

double mean_pair_distance(const torch::Tensor& emb, const std::vector<int64_t>& ia,
                          const std::vector<int64_t>& ib) {
  if (ia.size() != ib.size() || ia.empty()) throw internal_error("mean_pair_distance: bad pairs");
  auto e = f64(emb);
  auto a = e.index_select(0, torch::tensor(ia, torch::kLong));
  auto b = e.index_select(0, torch::tensor(ib, torch::kLong));
  return (a - b).pow(2).sum(1).sqrt().mean().item<double>();
}

std::vector<int64_t> sample_without_replacement(int64_t n, int64_t count, uint64_t seed) {
  if (count > n) throw internal_error("sample_without_replacement: count > n");
  std::vector<int64_t> idx(static_cast<size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  SplitMix64 rng(seed);  // the project's generator: the same draws with any standard library
  for (int64_t i = 0; i < count; ++i) std::swap(idx[size_t(i)], idx[size_t(rng.between(i, n - 1))]);
  idx.resize(size_t(count));
  return idx;
}

double diversity(const torch::Tensor& emb, int pairs, uint64_t seed) {
  check_2d(emb, "diversity");
  const int64_t n = emb.size(0);
  int64_t p = n <= pairs ? std::min<int64_t>(100, n) : pairs;
  if (p < 1) throw bad_input("diversity needs at least one embedding");
  return mean_pair_distance(emb, sample_without_replacement(n, p, seed),
                            sample_without_replacement(n, p, seed ^ 0x9e3779b97f4a7c15ull));
}

double multimodality(const torch::Tensor& emb, int pairs, uint64_t seed) {
  if (emb.dim() != 3) throw internal_error("multimodality: expected (texts, generations, dim)");
  const int64_t texts = emb.size(0), reps = emb.size(1);
  if (reps < pairs) throw bad_input("multimodality needs at least " + std::to_string(pairs) +
                                    " generations per text, got " + std::to_string(reps));
  double total = 0;
  for (int64_t t = 0; t < texts; ++t)
    total += mean_pair_distance(emb[t], sample_without_replacement(reps, pairs, seed + 2 * t),
                                sample_without_replacement(reps, pairs, seed + 2 * t + 1));
  return total / double(texts);
}

MeanInterval mean_interval(const std::vector<double>& v) {
  MeanInterval r;
  if (v.empty()) return r;
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  double var = 0;
  for (double x : v) var += (x - r.mean) * (x - r.mean);
  r.interval = 1.96 * std::sqrt(var / double(v.size())) / std::sqrt(double(v.size()));
  return r;
}

}  // namespace mg
