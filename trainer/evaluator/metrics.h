#pragma once
// The paper's text-to-motion metrics (docs/method.md#metrics), computed in
// float64. Embeddings: N items x D dims. Random choices take explicit index lists so
// an oracle can reproduce them; the *_sampled helpers draw those lists from a seed.
#include <torch/torch.h>

#include <cstdint>
#include <vector>

namespace mg {

// D_ij = sqrt(|t_i|^2 - 2 t_i.m_j + |m_j|^2) (clamped at 0 under the root). (B,B)
torch::Tensor euclidean_distance_matrix(const torch::Tensor& text, const torch::Tensor& motion);

// Hits of a batch: hits[k-1] = number of rows i whose own column i is among the k
// smallest distances of row i (k = 1..top_k, cumulative).
std::vector<int64_t> r_precision_hits(const torch::Tensor& dist, int top_k = 3);

// trace(D) of a batch; MM-Dist is the sum over batches divided by N.
double matching_distance_sum(const torch::Tensor& dist);

// Frechet distance between the Gaussians fitted to `a` (N,D) and `b` (M,D), sample
// covariance (N-1): |mu1-mu2|^2 + tr S1 + tr S2 - 2 tr sqrt(S1 S2), with
// tr sqrt(S1 S2) = sum sqrt(eig(S1^1/2 S2 S1^1/2)) (negative eigenvalues clamped to 0).
double frechet_distance(const torch::Tensor& a, const torch::Tensor& b);

// Mean of |emb[ia[k]] - emb[ib[k]]| over the pairs.
double mean_pair_distance(const torch::Tensor& emb, const std::vector<int64_t>& ia,
                          const std::vector<int64_t>& ib);
// Diversity: two independent draws of `pairs` indices without replacement (pairs is
// reduced to 100 when N <= pairs, as the reference), seeded.
double diversity(const torch::Tensor& emb, int pairs, uint64_t seed);
// MultiModality: emb (T texts, R generations, D); per text `pairs` first and second
// indices drawn without replacement from R; mean distance over pairs, then texts.
double multimodality(const torch::Tensor& emb, int pairs, uint64_t seed);

// `count` distinct indices from [0, n), in draw order (seeded Fisher-Yates prefix).
std::vector<int64_t> sample_without_replacement(int64_t n, int64_t count, uint64_t seed);

// Mean and the 95% half-interval 1.96 * sigma / sqrt(n), sigma the population std.
struct MeanInterval { double mean = 0, interval = 0; };
MeanInterval mean_interval(const std::vector<double>& values);

}  // namespace mg
