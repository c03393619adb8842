#include "sim/random/rng.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#if defined(__SSE2__) && !defined(NAVMC_RNG_SCALAR)
#include <emmintrin.h>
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

void Rng::refill() {
  // kBlocks independent Philox evaluations of counters next_block_ ... + kBlocks - 1.
  // The SSE2 path (x86-64 baseline) runs four blocks per vector; it computes
  // the same bits as philox4x32_10 (tested against it).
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
    alignas(16) std::uint32_t w[4][4];
    _mm_store_si128(reinterpret_cast<__m128i*>(w[0]), c0[v]);
    _mm_store_si128(reinterpret_cast<__m128i*>(w[1]), c1[v]);
    _mm_store_si128(reinterpret_cast<__m128i*>(w[2]), c2[v]);
    _mm_store_si128(reinterpret_cast<__m128i*>(w[3]), c3[v]);
    for (int j = 0; j < 4; ++j) {
      buffer_[static_cast<std::size_t>(2 * (4 * v + j))] = (static_cast<std::uint64_t>(w[1][j]) << 32) | w[0][j];
      buffer_[static_cast<std::size_t>(2 * (4 * v + j) + 1)] = (static_cast<std::uint64_t>(w[3][j]) << 32) | w[2][j];
    }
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
  for (int j = 0; j < n; ++j) out[j] = normal();
}

}  // namespace navmc::sim
