#include "trainer/vqvae/winograd_conv1d.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

#include "trainer/runtime/kernel_choice.h"

// The transforms are short fixed-size matrix applications vectorised over tiles; -O2's
// "very cheap" vectoriser leaves loops with a runtime trip count scalar.
#pragma GCC optimize("O3")
// The 64-byte vectors below never cross a call boundary (everything is always_inline).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace mg {
namespace {

// F(4,3) (Lavin & Gray 2016), interpolation points 0, 1, -1, 2, -2, inf. Correlation form:
// y[i] = sum_r w[r] x[i + r] for the tile's inputs x[0..5] and outputs y[0..3].
struct F43 {
  static constexpr int m = 4, alpha = 6;
  static constexpr double BT[6][6] = {{4, 0, -5, 0, 1, 0},   {0, -4, -4, 1, 1, 0},
                                      {0, 4, -4, -1, 1, 0},  {0, -2, -1, 2, 1, 0},
                                      {0, 2, -1, -2, 1, 0},  {0, 4, 0, -5, 0, 1}};
  static constexpr double G[6][3] = {{1.0 / 4, 0, 0},
                                     {-1.0 / 6, -1.0 / 6, -1.0 / 6},
                                     {-1.0 / 6, 1.0 / 6, -1.0 / 6},
                                     {1.0 / 24, 1.0 / 12, 1.0 / 6},
                                     {1.0 / 24, -1.0 / 12, 1.0 / 6},
                                     {0, 0, 1}};
  static constexpr double AT[4][6] = {{1, 1, 1, 1, 1, 0},
                                      {0, 1, -1, 2, -2, 0},
                                      {0, 1, 1, 4, 4, 0},
                                      {0, 1, -1, 8, -8, 1}};
};

// F(2,3), points 0, 1, -1, inf.
struct F23 {
  static constexpr int m = 2, alpha = 4;
  static constexpr double BT[4][4] = {{1, 0, -1, 0}, {0, 1, 1, 0}, {0, -1, 1, 0}, {0, 1, 0, -1}};
  static constexpr double G[4][3] = {{1, 0, 0}, {0.5, 0.5, 0.5}, {0.5, -0.5, 0.5}, {0, 0, 1}};
  static constexpr double AT[2][4] = {{1, 1, 1, 0}, {0, 1, -1, -1}};
};

// ---- Fixed-matrix application, vectorised over tiles ----------------------------------
// K(r, c) of a transform (Tr: its transpose) is known at compile time, so each output row
// is a straight sum with the zero entries dropped and +-1 entries as adds / subtracts.
// V is a scalar or a GCC vector of 64 bytes (16 floats / 8 doubles): AVX-512 where the
// CPU has it (see with_isa below), pairs of AVX2 / SSE registers otherwise.
#define MG_INLINE inline __attribute__((always_inline))

template <const auto& K, bool Tr>
struct Mat {
  static constexpr int KR = int(sizeof(K) / sizeof(K[0])), KC = int(sizeof(K[0]) / sizeof(K[0][0]));
  static constexpr int R = Tr ? KC : KR, C = Tr ? KR : KC;
  static constexpr double at(int r, int c) { return Tr ? K[c][r] : K[r][c]; }
  static constexpr int first(int r) {
    for (int c = 0; c < C; ++c)
      if (at(r, c) != 0) return c;
    return C;
  }
};

template <typename M, int r, int c, typename V>
MG_INLINE V row_rest(const V* v, V acc) {
  if constexpr (c == M::C) {
    return acc;
  } else {
    constexpr double k = M::at(r, c);
    if constexpr (k == 0) return row_rest<M, r, c + 1>(v, acc);
    else if constexpr (k == 1) return row_rest<M, r, c + 1>(v, acc + v[c]);
    else if constexpr (k == -1) return row_rest<M, r, c + 1>(v, acc - v[c]);
    else return row_rest<M, r, c + 1>(v, acc + v[c] * decltype(v[0][0] + 0)(k));
  }
}

template <typename M, int r, int c, typename S>
MG_INLINE S row_rest_scalar(const S* v, S acc) {
  if constexpr (c == M::C) {
    return acc;
  } else {
    constexpr double k = M::at(r, c);
    if constexpr (k == 0) return row_rest_scalar<M, r, c + 1>(v, acc);
    else if constexpr (k == 1) return row_rest_scalar<M, r, c + 1>(v, acc + v[c]);
    else if constexpr (k == -1) return row_rest_scalar<M, r, c + 1>(v, acc - v[c]);
    else return row_rest_scalar<M, r, c + 1>(v, acc + v[c] * S(k));
  }
}

// Output row r of M applied to inputs v[0..C).
template <typename M, int r, typename V, typename S>
MG_INLINE V row(const V* v) {
  constexpr int f = M::first(r);
  constexpr double k = f < M::C ? M::at(r, f) : 0.0;
  if constexpr (f == M::C) {
    return V{} * S(0);
  } else if constexpr (std::is_same_v<V, S>) {
    const S first = k == 1 ? v[f] : k == -1 ? -v[f] : v[f] * S(k);
    return row_rest_scalar<M, r, f + 1>(v, first);
  } else {
    V first;
    if constexpr (k == 1) first = v[f];
    else if constexpr (k == -1) first = -v[f];
    else first = v[f] * S(k);
    return row_rest<M, r, f + 1>(v, first);
  }
}

template <typename M, typename V, typename S, int... rs>
MG_INLINE void rows(const V* v, V* o, std::integer_sequence<int, rs...>) {
  ((o[rs] = row<M, rs, V, S>(v)), ...);
}

template <typename S>
struct Vec {
  typedef S type __attribute__((vector_size(64)));
  static constexpr int lanes = int(64 / sizeof(S));
};

// out[r*os + j] = sum_c M(r, c) in[c*is + j] for j < n.
template <typename M, typename S>
MG_INLINE void mat_apply(const S* __restrict in, int64_t is, S* __restrict out, int64_t os, int64_t n) {
  using V = typename Vec<S>::type;
  constexpr int L = Vec<S>::lanes;
  int64_t j = 0;
  for (; j + L <= n; j += L) {
    V v[M::C], o[M::R];
    for (int c = 0; c < M::C; ++c) std::memcpy(&v[c], in + c * is + j, sizeof(V));
    rows<M, V, S>(v, o, std::make_integer_sequence<int, M::R>{});
    for (int r = 0; r < M::R; ++r) std::memcpy(out + r * os + j, &o[r], sizeof(V));
  }
  for (; j < n; ++j) {
    S v[M::C], o[M::R];
    for (int c = 0; c < M::C; ++c) v[c] = in[c * is + j];
    rows<M, S, S>(v, o, std::make_integer_sequence<int, M::R>{});
    for (int r = 0; r < M::R; ++r) out[r * os + j] = o[r];
  }
}

// Runs f compiled for AVX-512 when the CPU has it (f and what it calls are always_inline,
// so they are compiled in the caller's target), else for the baseline ISA. Both do the
// same operations in the same order per element (no FMA contraction: ISO C++ mode).
template <typename F>
__attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,avx2,fma,bmi2"), noinline))
void run_avx512(const F& f) { f(); }

template <typename F>
void with_isa(const F& f) {
  static const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
  if (avx512) run_avx512(f);
  else f();
}

// Index tables of one (T_in, dilation, m, upsample) problem, shared by every row. Every
// row kernel is a gather through one of these tables followed by a dense transform;
// out-of-range reads go to a zero slot at the end of the gathered-from buffer.
struct Plan {
  int64_t t_in = 0, t = 0, d = 1, nt = 0;
  int m = 4, alpha = 6, fan = 0;
  std::vector<int32_t> in_idx;   // [alpha][nt]: x index read by tile j at offset k; t_in = zero padding
  std::vector<int32_t> out_idx;  // [m][nt]: output position of tile j's i-th output; t = past the end
  std::vector<int32_t> out_src;  // [t]: i*nt + j of the tile output that is position t
  std::vector<int32_t> dx_src;   // [fan][t_in]: the k*nt + j reading x index u, in increasing
                                 //   order (the fixed summation order of dx); alpha*nt = none
};

Plan make_plan(int64_t t_in, int64_t d, int m, bool up) {
  Plan p;
  p.t_in = t_in;
  p.t = up ? 2 * t_in : t_in;
  p.d = d;
  p.m = m;
  p.alpha = m + 2;
  std::vector<std::pair<int64_t, int64_t>> tiles;  // (phase, tile index within the phase)
  for (int64_t ph = 0; ph < std::min(d, p.t); ++ph) {
    const int64_t tp = (p.t - ph + d - 1) / d;
    for (int64_t s = 0; s < (tp + m - 1) / m; ++s) tiles.emplace_back(ph, s);
  }
  const int64_t nt = p.nt = int64_t(tiles.size());
  p.in_idx.assign(size_t(p.alpha * nt), int32_t(t_in));
  p.out_idx.assign(size_t(m * nt), int32_t(p.t));
  p.out_src.assign(size_t(p.t), -1);
  for (int64_t j = 0; j < nt; ++j) {
    const auto [ph, s] = tiles[size_t(j)];
    for (int k = 0; k < p.alpha; ++k) {
      const int64_t q = m * s - 1 + k, pos = ph + d * q;
      if (q >= 0 && pos < p.t) p.in_idx[size_t(k * nt + j)] = int32_t(up ? pos / 2 : pos);
    }
    for (int i = 0; i < m; ++i) {
      const int64_t pos = ph + d * (m * s + i);
      if (pos < p.t) {
        p.out_idx[size_t(i * nt + j)] = int32_t(pos);
        p.out_src[size_t(pos)] = int32_t(i * nt + j);
      }
    }
  }
  std::vector<std::vector<int32_t>> readers(static_cast<size_t>(t_in));
  for (size_t e = 0; e < p.in_idx.size(); ++e)
    if (p.in_idx[e] < t_in) readers[size_t(p.in_idx[e])].push_back(int32_t(e));
  for (const auto& r : readers) p.fan = std::max(p.fan, int(r.size()));
  p.dx_src.assign(size_t(p.fan * t_in), int32_t(p.alpha * nt));
  for (int64_t u = 0; u < t_in; ++u)
    for (size_t q = 0; q < readers[size_t(u)].size(); ++q)
      p.dx_src[size_t(int64_t(q) * t_in + u)] = readers[size_t(u)][q];
  return p;
}

// The alpha GEMMs. float32 goes to oneDNN's sgemm (the library behind libtorch's mkldnn
// convolutions; found at run time in the loaded libdnnl): its AVX-512 kernels outrun the
// OpenBLAS (Haswell kernel) behind at::bmm (figures: bench/README.md), whose own thread pool
// also competes with OpenMP's for the cores. Without libdnnl, and for float64, the products
// are at::bmm.
using dnnl_sgemm_fn = int (*)(char, char, int64_t, int64_t, int64_t, float, const float*, int64_t,
                              const float*, int64_t, float, float*, int64_t);

dnnl_sgemm_fn find_dnnl_sgemm() {
  static const dnnl_sgemm_fn fn = reinterpret_cast<dnnl_sgemm_fn>(dlsym(RTLD_DEFAULT, "dnnl_sgemm"));
  return fn;
}

// A row-major (trans 'N', ld = stride 0) or transposed (trans 'T', ld = stride 1) view.
bool blas_layout(const torch::Tensor& m, char& trans, int64_t& ld) {
  if (m.stride(1) == 1 && m.stride(0) >= std::max<int64_t>(1, m.size(1))) {
    trans = 'N';
    ld = m.stride(0);
    return true;
  }
  if (m.stride(0) == 1 && m.stride(1) >= std::max<int64_t>(1, m.size(0))) {
    trans = 'T';
    ld = m.stride(1);
    return true;
  }
  return false;
}

// out[a] = lhs[a] @ rhs[a] for every a (out contiguous; lhs, rhs may be transposed views).
void batched_mm(torch::Tensor& out, const torch::Tensor& lhs, const torch::Tensor& rhs) {
  const dnnl_sgemm_fn sgemm = find_dnnl_sgemm();
  if (sgemm && out.scalar_type() == torch::kFloat32) {
    for (int64_t a = 0; a < out.size(0); ++a) {
      const auto l = lhs[a], r = rhs[a];
      char tl, tr;
      int64_t ldl, ldr;
      if (!blas_layout(l, tl, ldl) || !blas_layout(r, tr, ldr)) break;  // not expected
      const int st = sgemm(tl, tr, out.size(1), out.size(2), l.size(1), 1.0f, l.data_ptr<float>(), ldl,
                           r.data_ptr<float>(), ldr, 0.0f, out[a].data_ptr<float>(), out.size(2));
      TORCH_CHECK(st == 0, "winograd_conv1d: dnnl_sgemm failed (status ", st, ")");
      if (a + 1 == out.size(0)) return;
    }
  }
  at::bmm_out(out, lhs, rhs);
}

// The transforms below work one channel at a time over all N samples: a sample alone has
// fewer tiles than a vector has lanes at the VQ-VAE's lengths (8 at 32 frames), so its
// transform would run in the scalar tail; the batch's N * tiles columns of one channel are
// contiguous in V and M and vectorise fully. Every element still goes through the same
// operations in the same order, so the grouping does not change a bit.
constexpr int64_t kChannelGrain = 2;  // channels per parallel chunk (one channel is N rows)

// Where tile output / tile input `e` = i*nt + j of one sample lies in a buffer holding
// all samples' tiles ([i][s*nt + j], `cols` = N*nt wide): i*cols + j, plus s*nt. Entries
// equal to `none` (a plan's "no tile" marker) map to `zero`, the start of a zero region
// `cols` long, so that adding s*nt still lands on a zero.
std::vector<int64_t> batch_index(const std::vector<int32_t>& e, int64_t nt, int64_t cols, int64_t none,
                                 int64_t zero) {
  std::vector<int64_t> out(e.size());
  for (size_t q = 0; q < e.size(); ++q)
    out[q] = e[q] == none ? zero : int64_t(e[q]) / nt * cols + int64_t(e[q]) % nt;
  return out;
}

// U[a][o][c] = sum_r G[a][r] w[o][c][r].
template <typename S, typename W>
void weight_transform(const S* w, S* u, int64_t cout, int64_t cin) {
  at::parallel_for(0, cout, 8, [&](int64_t b, int64_t e) {
    std::vector<S> wl(static_cast<size_t>(3 * cin));
    S* wlp = wl.data();
    with_isa([&]() __attribute__((always_inline)) {
      for (int64_t o = b; o < e; ++o) {
        const S* wr = w + o * cin * 3;
        for (int64_t c = 0; c < cin; ++c)
          for (int r = 0; r < 3; ++r) wlp[r * cin + c] = wr[c * 3 + r];
        mat_apply<Mat<W::G, false>>(wlp, cin, u + o * cin, cout * cin, cin);
      }
    });
  });
}

// dw[o][c][r] = sum_a G[a][r] dU[a][o][c].
template <typename S, typename W>
void weight_grad(const S* du, S* dw, int64_t cout, int64_t cin) {
  at::parallel_for(0, cout, 8, [&](int64_t b, int64_t e) {
    std::vector<S> wl(static_cast<size_t>(3 * cin));
    S* wlp = wl.data();
    with_isa([&]() __attribute__((always_inline)) {
      for (int64_t o = b; o < e; ++o) {
        mat_apply<Mat<W::G, true>>(du + o * cin, cout * cin, wlp, cin, cin);
        S* dwr = dw + o * cin * 3;
        for (int64_t c = 0; c < cin; ++c)
          for (int r = 0; r < 3; ++r) dwr[c * 3 + r] = wlp[r * cin + c];
      }
    });
  });
}

// V[a][c][n*nt + j] = (B^T x_tile(n, c, j))[a].
template <typename S, typename W>
void input_transform(const Plan& p, const S* x, S* v, int64_t n, int64_t cin) {
  const int64_t nt = p.nt, cols = n * nt, t_in = p.t_in;
  at::parallel_for(0, cin, kChannelGrain, [&](int64_t b, int64_t e) {
    std::vector<S> g(static_cast<size_t>(p.alpha * cols)), xp(static_cast<size_t>(t_in + 1));
    S* gp = g.data();
    S* xpp = xp.data();
    const int32_t* idx = p.in_idx.data();
    with_isa([&]() __attribute__((always_inline)) {
      xpp[t_in] = S(0);
      for (int64_t c = b; c < e; ++c) {
        for (int64_t s = 0; s < n; ++s) {
          std::memcpy(xpp, x + (s * cin + c) * t_in, size_t(t_in) * sizeof(S));
          for (int k = 0; k < p.alpha; ++k)
            for (int64_t j = 0; j < nt; ++j) gp[k * cols + s * nt + j] = xpp[idx[k * nt + j]];
        }
        mat_apply<Mat<W::BT, false>>(gp, cols, v + c * cols, cin * cols, cols);
      }
    });
  });
}

// y[n][o][t] = (A^T M)(tile of t) + bias[o].
template <typename S, typename W>
void output_transform(const Plan& p, const S* mm, const S* bias, S* y, int64_t n, int64_t cout) {
  const int64_t nt = p.nt, cols = n * nt, t = p.t;
  const std::vector<int64_t> src = batch_index(p.out_src, nt, cols, /*none: every t has a tile*/ -1, 0);
  at::parallel_for(0, cout, kChannelGrain, [&](int64_t b, int64_t e) {
    std::vector<S> h(static_cast<size_t>(p.m * cols));
    S* hp = h.data();
    const int64_t* srcp = src.data();
    with_isa([&]() __attribute__((always_inline)) {
      for (int64_t o = b; o < e; ++o) {
        mat_apply<Mat<W::AT, false>>(mm + o * cols, cout * cols, hp, cols, cols);
        const S bo = bias ? bias[o] : S(0);
        for (int64_t s = 0; s < n; ++s) {
          S* yr = y + (s * cout + o) * t;
          const S* hs = hp + s * nt;
          for (int64_t i = 0; i < t; ++i) yr[i] = hs[srcp[i]] + bo;
        }
      }
    });
  });
}

// dM[a][o][n*nt + j] = (A dY_tile)[a]; row sums of dY into rowsum[n*cout + o] (for db).
template <typename S, typename W>
void output_grad(const Plan& p, const S* dy, S* dm, S* rowsum, int64_t n, int64_t cout) {
  const int64_t nt = p.nt, cols = n * nt, t = p.t;
  at::parallel_for(0, cout, kChannelGrain, [&](int64_t b, int64_t e) {
    std::vector<S> h(static_cast<size_t>(p.m * cols)), dyp(static_cast<size_t>(t + 1));
    S* hp = h.data();
    S* dypp = dyp.data();
    const int32_t* idx = p.out_idx.data();
    with_isa([&]() __attribute__((always_inline)) {
      dypp[t] = S(0);
      for (int64_t o = b; o < e; ++o) {
        for (int64_t s = 0; s < n; ++s) {
          const S* dyr = dy + (s * cout + o) * t;
          if (dm) {
            std::memcpy(dypp, dyr, size_t(t) * sizeof(S));
            for (int i = 0; i < p.m; ++i)
              for (int64_t j = 0; j < nt; ++j) hp[i * cols + s * nt + j] = dypp[idx[i * nt + j]];
          }
          if (rowsum) {
            S acc = S(0);
            for (int64_t i = 0; i < t; ++i) acc += dyr[i];
            rowsum[s * cout + o] = acc;
          }
        }
        if (dm) mat_apply<Mat<W::AT, true>>(hp, cols, dm + o * cols, cout * cols, cols);
      }
    });
  });
}

// dx[n][c][u] = sum over the tile inputs that read u of (B dV)(tile), in the plan's
// fixed order.
template <typename S, typename W>
void input_grad(const Plan& p, const S* dv, S* dx, int64_t n, int64_t cin) {
  const int64_t nt = p.nt, cols = n * nt, t_in = p.t_in, ng = p.alpha * cols;
  const std::vector<int64_t> src = batch_index(p.dx_src, nt, cols, p.alpha * nt, ng);
  at::parallel_for(0, cin, kChannelGrain, [&](int64_t b, int64_t e) {
    std::vector<S> g(static_cast<size_t>(ng + cols), S(0));  // the last `cols` stay zero
    S* gp = g.data();
    const int64_t* srcp = src.data();
    const int fan = p.fan;
    with_isa([&]() __attribute__((always_inline)) {
      for (int64_t c = b; c < e; ++c) {
        mat_apply<Mat<W::BT, true>>(dv + c * cols, cin * cols, gp, cols, cols);
        for (int64_t s = 0; s < n; ++s) {
          S* dxr = dx + (s * cin + c) * t_in;
          const S* gs = gp + s * nt;
          for (int64_t u = 0; u < t_in; ++u) dxr[u] = gs[srcp[u]];
          for (int q = 1; q < fan; ++q)
            for (int64_t u = 0; u < t_in; ++u) dxr[u] += gs[srcp[q * t_in + u]];
        }
      }
    });
  });
}

template <typename W>
torch::Tensor forward_impl(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b,
                           const Plan& p, torch::Tensor& u, torch::Tensor& v) {
  const int64_t n = x.size(0), cin = x.size(1), cout = w.size(0), cols = n * p.nt;
  u = torch::empty({W::alpha, cout, cin}, x.options());
  v = torch::empty({W::alpha, cin, cols}, x.options());
  torch::Tensor mm = torch::empty({W::alpha, cout, cols}, x.options());
  auto y = torch::empty({n, cout, p.t}, x.options());
  AT_DISPATCH_FLOATING_TYPES(x.scalar_type(), "winograd_conv1d_forward", [&] {
    weight_transform<scalar_t, W>(w.data_ptr<scalar_t>(), u.data_ptr<scalar_t>(), cout, cin);
    input_transform<scalar_t, W>(p, x.data_ptr<scalar_t>(), v.data_ptr<scalar_t>(), n, cin);
    batched_mm(mm, u, v);
    output_transform<scalar_t, W>(p, mm.data_ptr<scalar_t>(),
                                  b.defined() ? b.data_ptr<scalar_t>() : nullptr,
                                  y.data_ptr<scalar_t>(), n, cout);
  });
  return y;
}

template <typename W>
void backward_impl(const torch::Tensor& dy, const torch::Tensor& u, const torch::Tensor& v,
                   const Plan& p, int64_t n, bool need_x, bool need_w, bool need_b,
                   torch::Tensor& dx, torch::Tensor& dw, torch::Tensor& db) {
  const int64_t cout = u.size(1), cin = u.size(2), cols = n * p.nt;
  auto opts = dy.options();
  torch::Tensor dm = (need_x || need_w) ? torch::empty({W::alpha, cout, cols}, opts) : torch::Tensor();
  torch::Tensor rowsum = need_b ? torch::empty({n, cout}, opts) : torch::Tensor();
  AT_DISPATCH_FLOATING_TYPES(dy.scalar_type(), "winograd_conv1d_backward", [&] {
    output_grad<scalar_t, W>(p, dy.data_ptr<scalar_t>(),
                             dm.defined() ? dm.data_ptr<scalar_t>() : nullptr,
                             need_b ? rowsum.data_ptr<scalar_t>() : nullptr, n, cout);
    if (need_b) {
      db = torch::empty({cout}, opts);
      const scalar_t* rs = rowsum.data_ptr<scalar_t>();
      scalar_t* dbp = db.data_ptr<scalar_t>();
      for (int64_t o = 0; o < cout; ++o) {
        scalar_t acc = 0;
        for (int64_t s = 0; s < n; ++s) acc += rs[s * cout + o];
        dbp[o] = acc;
      }
    }
    if (need_w) {
      torch::Tensor du = torch::empty({W::alpha, cout, cin}, opts);
      batched_mm(du, dm, v.transpose(1, 2));
      dw = torch::empty({cout, cin, 3}, opts);
      weight_grad<scalar_t, W>(du.data_ptr<scalar_t>(), dw.data_ptr<scalar_t>(), cout, cin);
    }
    if (need_x) {
      torch::Tensor dv = torch::empty({W::alpha, cin, cols}, opts);
      batched_mm(dv, u.transpose(1, 2), dm);
      dx = torch::empty({n, cin, p.t_in}, opts);
      input_grad<scalar_t, W>(p, dv.data_ptr<scalar_t>(), dx.data_ptr<scalar_t>(), n, cin);
    }
  });
}

struct WinogradConv1dFn : torch::autograd::Function<WinogradConv1dFn> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& w, const torch::Tensor& b, int64_t d,
                               bool up, int64_t m) {
    const Plan p = make_plan(x.size(2), d, int(m), up);
    torch::Tensor u, v, y;
    const auto xc = x.contiguous(), wc = w.contiguous();
    const auto bc = b.numel() > 0 ? b.contiguous() : torch::Tensor();
    y = m == 4 ? forward_impl<F43>(xc, wc, bc, p, u, v) : forward_impl<F23>(xc, wc, bc, p, u, v);
    ctx->save_for_backward({u, v});
    ctx->saved_data["d"] = d;
    ctx->saved_data["up"] = up;
    ctx->saved_data["m"] = m;
    ctx->saved_data["t_in"] = x.size(2);
    ctx->saved_data["n"] = x.size(0);
    ctx->saved_data["has_b"] = b.numel() > 0;
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const int64_t d = ctx->saved_data["d"].toInt(), m = ctx->saved_data["m"].toInt();
    const Plan p = make_plan(ctx->saved_data["t_in"].toInt(), d, int(m), ctx->saved_data["up"].toBool());
    const int64_t n = ctx->saved_data["n"].toInt();
    const bool need_x = ctx->needs_input_grad(0), need_w = ctx->needs_input_grad(1);
    const bool need_b = ctx->saved_data["has_b"].toBool() && ctx->needs_input_grad(2);
    torch::Tensor dx, dw, db;
    const auto dy = grads[0].contiguous();
    if (m == 4)
      backward_impl<F43>(dy, saved[0], saved[1], p, n, need_x, need_w, need_b, dx, dw, db);
    else
      backward_impl<F23>(dy, saved[0], saved[1], p, n, need_x, need_w, need_b, dx, dw, db);
    return {dx, dw, db, torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

int64_t winograd_tiles(int64_t t, int64_t d, int m) {
  int64_t tiles = 0;
  for (int64_t ph = 0; ph < std::min(d, t); ++ph) tiles += ((t - ph + d - 1) / d + m - 1) / m;
  return tiles;
}

int64_t conv1d_k3_direct_macs(int64_t t) { return 3 * t; }

int64_t conv1d_k3_winograd_macs(int64_t t, int64_t d, int m) { return winograd_tiles(t, d, m) * (m + 2); }

int winograd_pick_tile(int64_t t, int64_t d) {
  return conv1d_k3_winograd_macs(t, d, 4) <= conv1d_k3_winograd_macs(t, d, 2) ? 4 : 2;
}

torch::Tensor winograd_conv1d(const torch::Tensor& x, const torch::Tensor& weight,
                              const torch::Tensor& bias, int64_t dilation, bool upsample2,
                              int tile) {
  TORCH_CHECK(x.dim() == 3 && weight.dim() == 3 && weight.size(2) == 3 && weight.size(1) == x.size(1),
              "winograd_conv1d: x (N, C_in, T) and weight (C_out, C_in, 3) expected");
  TORCH_CHECK(x.device().is_cpu(), "winograd_conv1d: CPU tensors only");
  TORCH_CHECK(x.scalar_type() == weight.scalar_type(), "winograd_conv1d: x and weight dtypes differ");
  TORCH_CHECK(!bias.defined() || (bias.dim() == 1 && bias.size(0) == weight.size(0)),
              "winograd_conv1d: bias (C_out) expected");
  TORCH_CHECK(dilation >= 1 && x.size(2) >= 1, "winograd_conv1d: dilation >= 1 and T >= 1");
  const int64_t t = upsample2 ? 2 * x.size(2) : x.size(2);
  const int m = tile == 0 ? winograd_pick_tile(t, dilation) : tile;
  TORCH_CHECK(m == 2 || m == 4, "winograd_conv1d: tile 2 or 4");
  // Custom functions take no undefined tensors: "no bias" travels as an empty one.
  const auto b = bias.defined() ? bias : torch::empty({0}, x.options());
  return WinogradConv1dFn::apply(x, weight, b, dilation, upsample2, int64_t(m));
}

bool winograd_training_pays() {
  return use_fast_kernel("vqvae_winograd/2", [] {
    torch::AutoGradMode grad(true);
    // The paper VQ-VAE's first residual stack (width 512, dilations 9, 3, 1, a 64-frame
    // window at half rate) at its training batch of 32, whatever the model trained: the
    // verdict is one per CPU model, and a unit test's tiny model must not decide it (at
    // batch 4 the per-call overhead dominates and the verdict contradicts the full
    // training step's). Constant operands: the time does not depend on the values, and
    // drawing them would move the global generator, so that a run's weights would depend
    // on whether the cache existed.
    const int64_t n = 32, c = 512, t = 32, dilations[] = {9, 3, 1};
    const torch::Tensor x = torch::full({n, c, t}, 0.5).requires_grad_();
    std::vector<torch::Tensor> w, b;
    for (int i = 0; i < 3; ++i) {
      w.push_back(torch::full({c, c, 3}, 1.0 / double(3 * c)).requires_grad_());
      b.push_back(torch::full({c}, 0.01).requires_grad_());
    }
    const auto best = [&](bool winograd) {
      const auto step = [&] {
        torch::Tensor y = x;
        for (int i = 0; i < 3; ++i)
          y = winograd ? winograd_conv1d(y, w[i], b[i], dilations[i])
                       : torch::conv1d(y, w[i], b[i], 1, dilations[i], dilations[i]);
        y.sum().backward();
      };
      step();
      double s = 1e30;
      for (int i = 0; i < 3; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        step();
        s = std::min(s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      return s;
    };
    KernelTimes k;
    k.portable_s = best(false);
    k.fast_s = best(true);
    return k;
  });
}

}  // namespace mg
