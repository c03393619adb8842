#include "sim/random/rng.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "nav/core/cpu.hpp"

#if defined(__SSE2__) && !defined(NAVMC_RNG_SCALAR)
#include <emmintrin.h>
#endif
// AVX2 refill selected at run time (GCC / Clang on x86-64); the same bits.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(NAVMC_RNG_SCALAR)
#define NAVMC_RNG_AVX2 1
#include <immintrin.h>
#endif

namespace navmc::sim {

namespace {
// Random123 philox.h constants.
constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u, kPhiloxM1 = 0xCD9E8D57u;
constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u, kPhiloxW1 = 0xBB67AE85u;

inline void philox_round(std::uint32_t& c0, std::uint32_t& c1, std::uint32_t& c2, std::uint32_t& c3,
                         std::uint32_t k0, std::uint32_t k1) {
  const std::uint64_t p0 = static_cast<std::uint64_t>(kPhiloxM0) * c0;
  const std::uint64_t p1 = static_cast<std::uint64_t>(kPhiloxM1) * c2;
  const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
  const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
  c0 = hi1 ^ c1 ^ k0;
  c1 = lo1;
  c2 = hi0 ^ c3 ^ k1;
  c3 = lo0;
}

inline void philox10(std::uint32_t& c0, std::uint32_t& c1, std::uint32_t& c2, std::uint32_t& c3,
                     std::uint32_t k0, std::uint32_t k1) {
  for (int r = 0; r < 10; ++r) {
    if (r > 0) {  // key schedule (Weyl sequence) between rounds
      k0 += kPhiloxW0;
      k1 += kPhiloxW1;
    }
    philox_round(c0, c1, c2, c3, k0, k1);
  }
}
}  // namespace

std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> c, std::array<std::uint32_t, 2> k) {
  philox10(c[0], c[1], c[2], c[3], k[0], k[1]);
  return c;
}

Rng::Rng(std::uint64_t seed, std::uint64_t trial, std::uint32_t stream_id) {
  if (trial > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("Rng: trial index " + std::to_string(trial) + " outside [0, 2^32)");
  if (stream_id > stream::max_id)
    throw std::invalid_argument("Rng: stream id " + std::to_string(stream_id) + " above 2^24 - 1");
  key_ = {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)};
  trial_ = static_cast<std::uint32_t>(trial);
  stream_ = stream_id;
}

Rng Rng::substream(std::uint32_t sub) const {
  if (sub < 1 || sub > 255) throw std::invalid_argument("Rng::substream: number " + std::to_string(sub) + " outside [1, 255]");
  if ((stream_ >> 24) != 0) throw std::invalid_argument("Rng::substream: already a sub-stream");
  return Rng(key_, trial_, stream_ | (sub << 24));
}

#if defined(__SSE2__) && !defined(NAVMC_RNG_SCALAR)
namespace {
// hi and lo 32-bit halves of the four products a_j * m (SSE2 has 32x32->64 on lanes 0 and 2).
inline void mulhilo4(__m128i a, __m128i m, __m128i& hi, __m128i& lo) {
  const __m128i pe = _mm_mul_epu32(a, m);                      // products of lanes 0, 2
  const __m128i po = _mm_mul_epu32(_mm_srli_epi64(a, 32), m);  // products of lanes 1, 3
  const __m128i lo_e = _mm_shuffle_epi32(pe, _MM_SHUFFLE(2, 0, 2, 0));
  const __m128i lo_o = _mm_shuffle_epi32(po, _MM_SHUFFLE(2, 0, 2, 0));
  const __m128i hi_e = _mm_shuffle_epi32(pe, _MM_SHUFFLE(3, 1, 3, 1));
  const __m128i hi_o = _mm_shuffle_epi32(po, _MM_SHUFFLE(3, 1, 3, 1));
  lo = _mm_unpacklo_epi32(lo_e, lo_o);
  hi = _mm_unpacklo_epi32(hi_e, hi_o);
}
}  // namespace
#endif

#if defined(NAVMC_RNG_AVX2)
namespace {
// Eight Philox4x32-10 blocks in one AVX2 vector per counter word, selected at
// run time on CPUs that have AVX2 (integer arithmetic only: the same bits as
// the SSE2 and scalar paths, tested against philox4x32_10). Counters
// lo[j], hi[j] = block index of block j; out = the 16 words of the blocks in
// stream order.
__attribute__((target("avx2"))) void philox8_avx2(const std::uint32_t* lo, const std::uint32_t* hi,
                                                  std::uint32_t trial, std::uint32_t stream, std::uint32_t k0,
                                                  std::uint32_t k1, std::uint64_t* out) {
  __m256i c0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lo));
  __m256i c1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(hi));
  __m256i c2 = _mm256_set1_epi32(static_cast<int>(trial));
  __m256i c3 = _mm256_set1_epi32(static_cast<int>(stream));
  const __m256i m0 = _mm256_set1_epi32(static_cast<int>(kPhiloxM0)), m1 = _mm256_set1_epi32(static_cast<int>(kPhiloxM1));
  for (int r = 0; r < 10; ++r) {
    if (r > 0) {
      k0 += kPhiloxW0;
      k1 += kPhiloxW1;
    }
    // 32 x 32 -> 64 products of the even and odd elements; hi and lo halves by blends.
    const __m256i pe0 = _mm256_mul_epu32(c0, m0), po0 = _mm256_mul_epu32(_mm256_srli_epi64(c0, 32), m0);
    const __m256i pe1 = _mm256_mul_epu32(c2, m1), po1 = _mm256_mul_epu32(_mm256_srli_epi64(c2, 32), m1);
    const __m256i hi0 = _mm256_blend_epi32(_mm256_srli_epi64(pe0, 32), po0, 0xAA);
    const __m256i lo0 = _mm256_blend_epi32(pe0, _mm256_slli_epi64(po0, 32), 0xAA);
    const __m256i hi1 = _mm256_blend_epi32(_mm256_srli_epi64(pe1, 32), po1, 0xAA);
    const __m256i lo1 = _mm256_blend_epi32(pe1, _mm256_slli_epi64(po1, 32), 0xAA);
    const __m256i K0 = _mm256_set1_epi32(static_cast<int>(k0)), K1 = _mm256_set1_epi32(static_cast<int>(k1));
    c0 = _mm256_xor_si256(_mm256_xor_si256(hi1, c1), K0);
    c1 = lo1;
    c2 = _mm256_xor_si256(_mm256_xor_si256(hi0, c3), K1);
    c3 = lo0;
  }
  // Words of block b: (w1 << 32 | w0), (w3 << 32 | w2). In-lane unpacks give,
  // per 128-bit lane (blocks 0-3 and 4-7), the pairs of each block.
  const __m256i lo01 = _mm256_unpacklo_epi32(c0, c1), hi01 = _mm256_unpackhi_epi32(c0, c1);
  const __m256i lo23 = _mm256_unpacklo_epi32(c2, c3), hi23 = _mm256_unpackhi_epi32(c2, c3);
  const __m256i a = _mm256_unpacklo_epi64(lo01, lo23);  // blocks 0 | 4
  const __m256i b = _mm256_unpackhi_epi64(lo01, lo23);  // blocks 1 | 5
  const __m256i c = _mm256_unpacklo_epi64(hi01, hi23);  // blocks 2 | 6
  const __m256i d = _mm256_unpackhi_epi64(hi01, hi23);  // blocks 3 | 7
  __m256i* o = reinterpret_cast<__m256i*>(out);
  _mm256_storeu_si256(o + 0, _mm256_permute2x128_si256(a, b, 0x20));
  _mm256_storeu_si256(o + 1, _mm256_permute2x128_si256(c, d, 0x20));
  _mm256_storeu_si256(o + 2, _mm256_permute2x128_si256(a, b, 0x31));
  _mm256_storeu_si256(o + 3, _mm256_permute2x128_si256(c, d, 0x31));
}

}  // namespace
#endif

void Rng::refill() {
  // kBlocks independent Philox evaluations of counters next_block_ ... + kBlocks - 1.
  // The SSE2 path (x86-64 baseline) runs four blocks per vector; it computes
  // the same bits as philox4x32_10 (tested against it).
#if defined(NAVMC_RNG_AVX2)
  static_assert(kBlocks == 8);
  if (nav::cpu::simd() == nav::cpu::Simd::avx2) {
    alignas(32) std::uint32_t lo[8], hi[8];
    for (int j = 0; j < 8; ++j) {
      const std::uint64_t b = next_block_ + static_cast<std::uint64_t>(j);
      lo[j] = static_cast<std::uint32_t>(b);
      hi[j] = static_cast<std::uint32_t>(b >> 32);
    }
    philox8_avx2(lo, hi, trial_, stream_, key_[0], key_[1], buffer_.data());
    next_block_ += kBlocks;
    pos_ = 0;
    return;
  }
#endif
#if defined(__SSE2__) && !defined(NAVMC_RNG_SCALAR)
  static_assert(kBlocks % 4 == 0);
  constexpr int V = kBlocks / 4;
  __m128i c0[V], c1[V], c2[V], c3[V];
  for (int v = 0; v < V; ++v) {
    const std::uint64_t b0 = next_block_ + static_cast<std::uint64_t>(4 * v);
    alignas(16) std::uint32_t lo[4], hi[4];
    for (int j = 0; j < 4; ++j) {
      lo[j] = static_cast<std::uint32_t>(b0 + static_cast<std::uint64_t>(j));
      hi[j] = static_cast<std::uint32_t>((b0 + static_cast<std::uint64_t>(j)) >> 32);
    }
    c0[v] = _mm_load_si128(reinterpret_cast<const __m128i*>(lo));
    c1[v] = _mm_load_si128(reinterpret_cast<const __m128i*>(hi));
    c2[v] = _mm_set1_epi32(static_cast<int>(trial_));
    c3[v] = _mm_set1_epi32(static_cast<int>(stream_));
  }
  const __m128i m0 = _mm_set1_epi32(static_cast<int>(kPhiloxM0)), m1 = _mm_set1_epi32(static_cast<int>(kPhiloxM1));
  std::uint32_t k0 = key_[0], k1 = key_[1];
  for (int r = 0; r < 10; ++r) {
    if (r > 0) {
      k0 += kPhiloxW0;
      k1 += kPhiloxW1;
    }
    const __m128i K0 = _mm_set1_epi32(static_cast<int>(k0)), K1 = _mm_set1_epi32(static_cast<int>(k1));
    for (int v = 0; v < V; ++v) {
      __m128i hi0, lo0, hi1, lo1;
      mulhilo4(c0[v], m0, hi0, lo0);
      mulhilo4(c2[v], m1, hi1, lo1);
      const __m128i n0 = _mm_xor_si128(_mm_xor_si128(hi1, c1[v]), K0);
      const __m128i n2 = _mm_xor_si128(_mm_xor_si128(hi0, c3[v]), K1);
      c0[v] = n0;
      c1[v] = lo1;
      c2[v] = n2;
      c3[v] = lo0;
    }
  }
  for (int v = 0; v < V; ++v) {
    // Words of block b: (w1 << 32 | w0), (w3 << 32 | w2), by unpacking the lanes.
    const __m128i lo01 = _mm_unpacklo_epi32(c0[v], c1[v]), hi01 = _mm_unpackhi_epi32(c0[v], c1[v]);
    const __m128i lo23 = _mm_unpacklo_epi32(c2[v], c3[v]), hi23 = _mm_unpackhi_epi32(c2[v], c3[v]);
    __m128i* o = reinterpret_cast<__m128i*>(buffer_.data() + 8 * v);
    _mm_storeu_si128(o + 0, _mm_unpacklo_epi64(lo01, lo23));
    _mm_storeu_si128(o + 1, _mm_unpackhi_epi64(lo01, lo23));
    _mm_storeu_si128(o + 2, _mm_unpacklo_epi64(hi01, hi23));
    _mm_storeu_si128(o + 3, _mm_unpackhi_epi64(hi01, hi23));
  }
#else
  std::uint32_t c0[kBlocks], c1[kBlocks], c2[kBlocks], c3[kBlocks];
  for (int b = 0; b < kBlocks; ++b) {
    const std::uint64_t block = next_block_ + static_cast<std::uint64_t>(b);
    c0[b] = static_cast<std::uint32_t>(block);
    c1[b] = static_cast<std::uint32_t>(block >> 32);
    c2[b] = trial_;
    c3[b] = stream_;
  }
  for (int b = 0; b < kBlocks; ++b) philox10(c0[b], c1[b], c2[b], c3[b], key_[0], key_[1]);
  for (int b = 0; b < kBlocks; ++b) {
    buffer_[2 * b] = (static_cast<std::uint64_t>(c1[b]) << 32) | c0[b];
    buffer_[2 * b + 1] = (static_cast<std::uint64_t>(c3[b]) << 32) | c2[b];
  }
#endif
  next_block_ += kBlocks;
  pos_ = 0;
}

double Rng::normal_slow(std::uint64_t bits) {
  using namespace detail;
  for (;;) {
    const int i = static_cast<int>(bits & 0xFF);
    const double u = static_cast<double>(static_cast<std::int64_t>((bits >> 10) | 1u) -
                                         (std::int64_t{1} << 53)) * 0x1.0p-53;
    const double au = std::fabs(u);
    if (au < kZigK[i]) return u * kZigX[i];
    if (i == 0) {
      // Base strip beyond r: the exact normal tail (Marsaglia 1964).
      double a, b;
      do {
        a = -std::log(uniform_pos()) / kZigR;
        b = -std::log(uniform_pos());
      } while (2.0 * b < a * a);
      return u < 0.0 ? -(kZigR + a) : kZigR + a;
    }
    // Wedge of layer i: x in [x[i+1], x[i]), y uniform in [f(x[i]), f(x[i+1])].
    const double x = u * kZigX[i];
    const double y = kZigF[i] + uniform() * (kZigF[i + 1] - kZigF[i]);
    if (y < std::exp(-0.5 * x * x)) return x;
    bits = next_u64();
  }
}

void Rng::fill_normal(double* out, int n) {
  // normal() in a loop, with the buffer check hoisted: the words left in the
  // buffer go through the ziggurat's fast path until one falls outside its
  // layer's core; that word (and any further words it needs) goes to
  // normal_slow, exactly as normal() would, so the draws are the same bits.
  // (The fast path is normal()'s, written out here: a shared helper with an
  // out-parameter cost 48 instructions per trial-epoch, 2%, in callgrind.)
  using namespace detail;
  int j = 0;
  while (j < n) {
    if (pos_ == kBufferWords) refill();
    const int m = std::min(n - j, kBufferWords - pos_);
    const std::uint64_t* w = buffer_.data() + pos_;
    int t = 0;
    for (; t < m; ++t) {
      const std::uint64_t bits = w[t];
      const int i = static_cast<int>(bits & 0xFF);
      const double u = static_cast<double>(static_cast<std::int64_t>((bits >> 10) | 1u) -
                                           (std::int64_t{1} << 53)) * 0x1.0p-53;
      if (!(std::fabs(u) < kZigK[i])) break;
      out[j + t] = u * kZigX[i];
    }
    pos_ += t;
    j += t;
    if (t < m) out[j++] = normal_slow(buffer_[static_cast<std::size_t>(pos_++)]);
  }
}

}  // namespace navmc::sim
