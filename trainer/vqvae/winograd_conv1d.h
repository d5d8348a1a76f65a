#pragma once
// Winograd minimal-filtering 1-D convolution for the VQ-VAE's kernel-3 convolutions
// (stride 1, zero padding = dilation, any dilation), with a hand-written backward.
//
// Why: a training step of the paper-size VQ-VAE (batch 32 x 64 frames) is 104.9 GFLOP of
// convolutions, 80.8 of it in k3 layers, and the direct algorithm (mkldnn) already runs at a
// large share of an AVX-512 CPU's peak (bench/README.md), so the way to be faster is fewer
// multiplications for the same math: with this, 68.2 GFLOP per step (1.54x fewer; see
// bench/vqvae). The GEMMs go to oneDNN's sgemm (faster than OpenBLAS's Haswell kernel behind
// at::bmm on AVX-512 CPUs), so the transforms, a large part of this function's time, are
// what keeps the end-to-end gain well under 1.54x.
//
// Math. Dilation d is d interleaved ordinary k3 convolutions, one per phase
// p = t mod d (outputs p, p+d, p+2d, ... read only inputs of the same phase). Each phase
// is cut into tiles of m consecutive outputs, which read m+2 consecutive inputs
// (alpha = m+2). With the Winograd matrices B (alpha x alpha), G (alpha x 3),
// A (alpha x m) of F(m,3) (points 0, +-1, +-2, inf for m = 4; 0, +-1, inf for m = 2):
//   V[a] = (B^T x_tile)[a]            input transform, per (sample, channel, tile)
//   U[a] = (G w)[a]                   weight transform, per (c_out, c_in)
//   M[a] = U[a] @ V[a]                alpha GEMMs (C_out x C_in) @ (C_in x N*tiles)
//   y_tile = A^T M (+ bias)           output transform
// so a tile costs alpha = m+2 multiply-accumulates per (c_in, c_out) instead of 3m:
// F(4,3) 6 vs 12 (2x fewer FLOPs), F(2,3) 4 vs 6 (1.5x). Backward is the transpose of
// every linear step: dM = A dY, dV[a] = U[a]^T dM[a], dU[a] = dM[a] V[a]^T,
// dx = B dV (overlapping tiles summed in a fixed order: deterministic, no atomics),
// dw = G^T dU, db = sum dY. The transforms are single-pass loops over the channels of
// the channels-first (N, C, T) tensors, each vectorised over all N samples' tiles of
// that channel (one sample's tiles are fewer than a vector's lanes at 16-32 frames),
// parallel over channels on the intra-op threads.
//
// Tile waste: outputs past a phase's end are computed and dropped, so a phase of length
// T_p costs ceil(T_p/m)*(m+2). For short, strongly dilated inputs (T=16, d=9: phases of
// length 1-2) m = 2 is cheaper; tile = 0 picks the cheaper m (cost model below).
//
// Numerics: F(4,3) in float32 has a few times the rounding error of direct convolution
// (its transforms have entries up to 8 and 1/24); see winograd_conv1d_test.cpp for
// the measured errors against torch::conv1d.
//
// `upsample2` fuses a nearest x2 upsample in front of the convolution (the decoder's
// Upsample + Conv): the input transform reads x[t/2] and the input gradient sums the
// two high-rate positions of each low-rate sample.
#include <torch/torch.h>

#include <cstdint>

namespace mg {

// y = conv1d(upsample2 ? repeat_interleave(x, 2, -1) : x, weight, bias, stride 1,
// padding d, dilation d). x (N, C_in, T_in) float or double, weight (C_out, C_in, 3),
// bias (C_out) or undefined. tile: 2, 4, or 0 (pick by cost). Differentiable in x,
// weight and bias (only the gradients autograd asks for are computed).
torch::Tensor winograd_conv1d(const torch::Tensor& x, const torch::Tensor& weight,
                              const torch::Tensor& bias, int64_t dilation,
                              bool upsample2 = false, int tile = 0);

// Tiles of one sample for a length-t output at dilation d with tile size m.
int64_t winograd_tiles(int64_t t, int64_t dilation, int m);
// The tile size winograd_conv1d(tile = 0) uses: the m in {4, 2} with fewer
// multiply-accumulates (ties go to 4: fewer tiles, less transform work).
int winograd_pick_tile(int64_t t, int64_t dilation);

// Multiply-accumulates per (sample, c_in, c_out) of one forward of a k3 convolution with
// output length t: direct 3t, Winograd tiles*(m+2). FLOPs = 2 * N * C_in * C_out * this.
int64_t conv1d_k3_direct_macs(int64_t t);
int64_t conv1d_k3_winograd_macs(int64_t t, int64_t dilation, int m);

// Whether training through winograd_conv1d beats torch::conv1d on this CPU: the
// per-CPU kernel choice "vqvae_winograd/2" (trainer/runtime/kernel_choice.h), timed on
// one forward + backward of a paper-size residual stack and cached per CPU model. The
// two paths round differently, so a run must keep the path it started with.
bool winograd_training_pays();

}  // namespace mg
