// libtorch's CPU dropout and multinomial draws without dispatch (see the header for why).
//
// What torch does (libtorch 1.13, no MKL), per element in memory order, with u =
// (random64() & (2^53 - 1)) * 2^-53 and random64() two mt19937 outputs, the first the
// high word:
// - dropout: noise = empty_like(x); noise.bernoulli_(1 - p) keeps the element when
//   u < 1 - p; noise /= (1 - p) in float32; the result is x * noise (MulBackward).
// - multinomial, one sample: q = empty_like(p).exponential_(1) = float(-log(1 - u));
//   q = p / q; the index of the first maximum of q (a NaN counts as the maximum).
// Dropout's mask is drawn from the same engine state block by block (the twist of 624
// words at a time, the tempering and the comparison in loops compiled for the CPU), and
// the engine written back; multinomial's draws go through the generator's own random64()
// and the distributions' own header code.
#include "trainer/runtime/torch_draws.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Context.h>
#include <ATen/core/TransformationHelper.h>
#include <ATen/ops/dropout.h>
#include <ATen/ops/empty.h>
#include <ATen/ops/multinomial.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <mutex>

#include "core/error.h"

namespace mg {
namespace {

constexpr int kN = at::MERSENNE_STATE_N, kM = at::MERSENNE_STATE_M;

// Eight lanes of 32 or four of 64 bits (GCC vector extensions), each loop compiled twice on
// x86-64 and picked at load time: AVX2 where the CPU has it, the baseline otherwise. The
// scalar tails are the same math.
#if defined(__x86_64__)
#define MG_PER_CPU __attribute__((target_clones("avx2", "default")))
#else
#define MG_PER_CPU
#endif
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "compare_pairs reads word pairs as little-endian");
typedef uint32_t u32x8 __attribute__((vector_size(32)));
typedef uint64_t u64x4 __attribute__((vector_size(32)));
typedef int64_t i64x4 __attribute__((vector_size(32)));
typedef int32_t i32x4 __attribute__((vector_size(16)));

template <typename V>
inline V twist(V u, V v) {
  return (((u & at::UMASK) | (v & at::LMASK)) >> 1) ^ (-(v & 1u) & at::MATRIX_A);
}
template <typename V>
inline V temper(V y) {
  y ^= y >> 11;
  y ^= (y << 7) & 0x9d2c5680u;
  y ^= (y << 15) & 0xefc60000u;
  return y ^ (y >> 18);
}
inline u32x8 load8(const uint32_t* p) {
  u32x8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// mt19937_engine::next_state, its three loops, eight words at a time: word j reads words
// j + 1 and j + 397 (mod 624), none of them written earlier in its own group of eight.
MG_PER_CPU void refill(uint32_t* p) {
  int j = 0;
  for (; j + 8 <= kN - kM; j += 8) {
    const u32x8 w = load8(p + j + kM) ^ twist(load8(p + j), load8(p + j + 1));
    std::memcpy(p + j, &w, sizeof w);
  }
  for (; j < kN - kM; ++j) p[j] = p[j + kM] ^ twist(p[j], p[j + 1]);
  for (; j + 8 <= kN - 1; j += 8) {
    const u32x8 w = load8(p + j + kM - kN) ^ twist(load8(p + j), load8(p + j + 1));
    std::memcpy(p + j, &w, sizeof w);
  }
  for (; j < kN - 1; ++j) p[j] = p[j + kM - kN] ^ twist(p[j], p[j + 1]);
  p[kN - 1] = p[kM - 1] ^ twist(p[kN - 1], p[0]);
}

MG_PER_CPU void temper_words(const uint32_t* src, uint32_t* out, int64_t k) {
  int64_t i = 0;
  for (; i + 8 <= k; i += 8) {
    const u32x8 y = temper(load8(src + i));
    std::memcpy(out + i, &y, sizeof y);
  }
  for (; i < k; ++i) out[i] = temper(src[i]);
}

// noise[i] = scale when v < threshold, else 0, v = ((hi << 32) | lo) & (2^53 - 1) for the
// word pair (hi, lo) = (words[2i], words[2i + 1]) (random64's order).
MG_PER_CPU void compare_pairs(const uint32_t* words, int64_t m, uint64_t threshold, float scale, float* noise) {
  constexpr uint64_t kMask53 = (uint64_t(1) << 53) - 1;
  int32_t scale_bits;
  std::memcpy(&scale_bits, &scale, sizeof scale);
  const i64x4 t = i64x4{} + int64_t(threshold);
  int64_t i = 0;
  for (; i + 4 <= m; i += 4) {
    u64x4 x;
    std::memcpy(&x, words + 2 * i, sizeof x);  // lane = hi | lo << 32 (little-endian)
    const u64x4 v = ((x << 32) | (x >> 32)) & kMask53;
    const i64x4 keep = i64x4(v) < t;           // v < 2^53: the signed compare is exact
    const i32x4 bits = __builtin_convertvector(keep, i32x4) & scale_bits;
    std::memcpy(noise + i, &bits, sizeof bits);
  }
  for (; i < m; ++i) {
    const uint64_t v = ((uint64_t(words[2 * i]) << 32) | words[2 * i + 1]) & kMask53;
    noise[i] = v < threshold ? scale : 0.0f;
  }
}

// The engine's next `count` outputs, tempered, in order. The engine draws state[next_++]
// after `if (--left_ == 0) next_state()`, so left_ - 1 words are ready before a refill.
void draw(at::mt19937_data_pod& s, uint32_t* out, int64_t count) {
  while (count > 0) {
    if (s.left_ <= 1) {
      refill(s.state_.data());
      s.left_ = kN + 1;  // the refilling draw does not count down: 624 words ready
      s.next_ = 0;
    }
    const int64_t k = std::min<int64_t>(count, s.left_ - 1);
    temper_words(s.state_.data() + s.next_, out, k);
    s.next_ += uint32_t(k);
    s.left_ -= int(k);
    out += k;
    count -= k;
  }
}

#undef MG_PER_CPU

}  // namespace

bool exact_torch_draws(const at::Tensor& x) {
  return !at::hasMKL() && x.device().is_cpu() && x.scalar_type() == at::kFloat;
}

at::Tensor dropout_noise(const at::Tensor& x, double p) {
  if (!exact_torch_draws(x) || !(p > 0 && p < 1))
    throw internal_error("dropout_noise: needs a float32 CPU tensor, a libtorch without MKL and 0 < p < 1");
  const double keep = 1 - p;
  // u < keep with u = v * 2^-53 exactly (v < 2^53): v < keep * 2^53, i.e. v < ceil(keep * 2^53).
  const auto threshold = uint64_t(std::ceil(std::ldexp(keep, 53)));
  const float scale = 1.0f / float(keep);  // noise.div_(1 - p): the scalar taken as float
  at::Tensor noise = at::empty(x.sizes(), x.options().memory_format(at::MemoryFormat::Contiguous));
  float* out = noise.data_ptr<float>();
  const int64_t n = noise.numel();

  at::Generator gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  auto* impl = at::check_generator<at::CPUGeneratorImpl>(gen);
  at::mt19937_data_pod state = impl->engine().data();
  constexpr int64_t kBlock = 2048;  // elements per pass: 16 KB of words, in L1
  std::array<uint32_t, 2 * kBlock> words;
  for (int64_t i0 = 0; i0 < n; i0 += kBlock) {
    const int64_t m = std::min(kBlock, n - i0);
    draw(state, words.data(), 2 * m);
    compare_pairs(words.data(), m, threshold, scale, out + i0);
  }
  at::mt19937 engine;
  engine.set_data(state);
  impl->set_engine(engine);
  return noise;
}

at::Tensor train_dropout(const at::Tensor& x, double p) {
  if (p <= 0 || p >= 1 || x.numel() == 0 || !exact_torch_draws(x)) return at::dropout(x, p, true);
  return x * dropout_noise(x, p);
}

int64_t draw_categorical(const at::Tensor& probs, at::Generator& gen) {
  auto torch_draw = [&] { return at::multinomial(probs, 1, false, gen).item<int64_t>(); };
  if (probs.dim() != 1 || probs.numel() == 0 || !exact_torch_draws(probs)) return torch_draw();
  const at::Tensor pc = probs.contiguous();
  const float* p = pc.data_ptr<float>();
  const int64_t n = pc.numel();
  bool positive = false;
  for (int64_t j = 0; j < n; ++j) {
    if (!(p[j] >= 0) || std::isinf(p[j])) return torch_draw();  // torch's checks and errors
    positive = positive || p[j] > 0;
  }
  if (!positive) return torch_draw();

  constexpr uint64_t kMask53 = (uint64_t(1) << 53) - 1;
  std::lock_guard<std::mutex> lock(gen.mutex());
  auto* impl = at::check_generator<at::CPUGeneratorImpl>(gen);
  int64_t best = 0, first_nan = -1;
  float best_q = 0;
  for (int64_t j = 0; j < n; ++j) {
    const uint64_t r = impl->random64();  // drawn for every element, as torch does
    float q;
    if (p[j] == 0 && (r & kMask53) != 0) {
      q = 0.0f;  // 0 / e with e > 0: the logarithm is not needed
    } else {
      const double u = at::transformation::uniform_real<double>(r, 0.0, 1.0);
      q = p[j] / static_cast<float>(at::transformation::exponential<double>(u, 1.0));
    }
    if (std::isnan(q)) {
      if (first_nan < 0) first_nan = j;
    } else if (j == 0 || q > best_q) {
      best = j;
      best_q = q;
    }
  }
  return first_nan >= 0 ? first_nan : best;
}

}  // namespace mg
