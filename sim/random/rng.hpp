// Random streams of navmc: one counter-based generator per
// (scenario seed, trial index, stream id), and our own normal sampler.
//
// Generator: Philox4x32-10 (Salmon, Moraes, Dror, Shaw, "Parallel random
// numbers: as easy as 1, 2, 3", SC'11; Random123). It is a keyed bijection of
// a 128-bit counter. navmc uses
//   key     = the scenario seed (64 bits, low word first),
//   counter = [block index low, block index high, trial index, stream id]
//             (32-bit words; block index = position in the stream / 2 words).
// Independence argument: for one key the map counter -> output is a
// bijection, so two streams with different (trial, stream) never share an
// input block and never overlap, whatever their lengths (2^64 blocks each);
// Philox passes TestU01 BigCrush for any fixed key with structured counters
// (Salmon et al., sec. 5), which is exactly how it is used here. Nothing else
// enters: a trial's draws are fixed by (seed, trial, stream) alone, so they do
// not depend on the thread count, the scheduling or on which other trials run.
// To rerun trial 37 alone, build its streams with trial = 37: the numbers are
// the same bits as in the full run.
//
// Stream ids are 24 bits; the top 8 bits of counter word 3 number the
// sub-streams of a stream (Rng::substream), so that a sensor given one stream
// can give each of its terms its own.
//
// Speed: blocks are generated eight at a time: in one AVX2 vector on x86-64
// CPUs that have AVX2 (chosen at run time), else four per SSE2 vector; other
// targets (or -DNAVMC_RNG_SCALAR) run the portable scalar code. All three give
// the same bits (integer arithmetic only). Measured on the (shared) development machine:
// about 3-5 ns per 64-bit word and 5-7 ns per normal.
//
// Word sequence of a stream: block b = philox(key, [b_lo, b_hi, trial,
// stream]) gives words w0..w3; the stream's 64-bit values are
// (w1 << 32 | w0), (w3 << 32 | w2), then block b + 1, ... The Philox words are
// the same bits on every platform (Random123 known-answer vectors are tested).
//
// Normal sampler: 256-layer ziggurat (Marsaglia & Tsang 2000, with the layer
// index and the uniform taken from disjoint bits of one 64-bit word, as
// Doornik 2005 recommends) and Marsaglia's (1964) exact tail beyond r. The
// tables are generated once in 60-digit arithmetic (make_ziggurat_tables.py)
// and stored as hex literals, so they are the same bits everywhere; only the
// rare wedge and tail steps call std::exp/std::log (1.5% and 0.026% of
// draws), whose last-bit behaviour is the C library's.
// One normal costs about one 64-bit word; std::normal_distribution is not
// used because its algorithm is implementation-defined.
#pragma once

#include <array>
#include <cstdint>

namespace navmc::sim {

/// Named stream ids. Each term of each sensor has its own stream, so that
/// switching a term on or off, or adding a new term with a new id, never
/// shifts the draws of the others. Never renumber an id; append new ones.
namespace stream {
inline constexpr std::uint32_t imu_turn_on = 1;     // draw_imu_errors: turn-on biases, M, G_g, initial GM states
inline constexpr std::uint32_t imu_in_run = 2;      // ImuSensor; its terms use sub-streams (imu_sub)
inline constexpr std::uint32_t gnss_noise = 3;      // GnssReceiver; its terms use sub-streams (gnss_sub)
inline constexpr std::uint32_t initial_errors = 4;  // initial navigation errors of the filter
inline constexpr std::uint32_t trajectory = 5;      // random elements of the truth, if any
inline constexpr std::uint32_t gnss_satellites = 6; // SatelliteFixReceiver: per-satellite ranging errors, receiver clock (ranging_sub)
inline constexpr std::uint32_t vehicle = 7;         // land vehicle: mounting, odometer, constraint and stationary noise (vehicle_sub)
inline constexpr std::uint32_t user = 1u << 16;     // first id free for experiments and tests
inline constexpr std::uint32_t max_id = (1u << 24) - 1;  // ids are 24 bits; the top 8 bits number sub-streams
}  // namespace stream

/// Sub-streams of stream::imu_in_run (one per in-run term).
namespace imu_sub {
inline constexpr std::uint32_t noise = 1;             // ARW / VRW increments
inline constexpr std::uint32_t bias_instability = 2;  // Gauss-Markov driving noise
inline constexpr std::uint32_t random_walk = 3;       // bias random-walk driving noise
}  // namespace imu_sub
/// Sub-streams of stream::gnss_noise.
namespace gnss_sub {
inline constexpr std::uint32_t position = 1;    // white position noise (NED)
inline constexpr std::uint32_t velocity = 2;    // white velocity noise (NED)
inline constexpr std::uint32_t correlated = 3;  // correlated position error (Gauss-Markov, NED)
}  // namespace gnss_sub

/// Philox4x32-10 of one counter block under a key (Random123 definition).
std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> counter,
                                           std::array<std::uint32_t, 2> key);

/// One random stream. Move-only: a copied engine would repeat its draws.
class Rng {
 public:
  /// trial must be below 2^32 and stream_id at most stream::max_id;
  /// throws std::invalid_argument otherwise.
  Rng(std::uint64_t seed, std::uint64_t trial, std::uint32_t stream_id);
  Rng(Rng&&) noexcept = default;
  Rng& operator=(Rng&&) noexcept = default;
  Rng(const Rng&) = delete;
  Rng& operator=(const Rng&) = delete;

  /// Next 64-bit word of the stream.
  std::uint64_t next_u64() {
    if (pos_ == kBufferWords) refill();
    return buffer_[pos_++];
  }
  /// Uniform on [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform on (0, 1], for logarithms.
  double uniform_pos() { return static_cast<double>((next_u64() >> 11) + 1) * 0x1.0p-53; }
  /// Standard normal N(0, 1) (ziggurat).
  double normal();
  /// out[0..n) = successive normal() draws (the same numbers, in order).
  void fill_normal(double* out, int n);

  /// A fresh stream (at its start) of the same seed and trial, numbered
  /// sub in [1, 255] under this stream: counter word 3 = stream_id | sub << 24.
  /// Distinct from every top-level stream and every other sub-stream.
  Rng substream(std::uint32_t sub) const;

  /// Number of 64-bit words consumed so far.
  std::uint64_t words_used() const { return next_block_ * 2 - (kBufferWords - pos_); }

 private:
  static constexpr int kBlocks = 8;                    // Philox blocks per refill
  static constexpr int kBufferWords = 2 * kBlocks;     // 64-bit words per refill
  void refill();
  double normal_slow(std::uint64_t bits);

  Rng(std::array<std::uint32_t, 2> key, std::uint32_t trial, std::uint32_t stream_word)
      : key_(key), trial_(trial), stream_(stream_word) {}

  std::array<std::uint32_t, 2> key_{};
  std::uint32_t trial_ = 0, stream_ = 0;
  std::uint64_t next_block_ = 0;  // index of the next block to generate
  std::array<std::uint64_t, kBufferWords> buffer_{};
  int pos_ = kBufferWords;
};

namespace detail {
#include "sim/random/ziggurat_tables.inc"
}  // namespace detail

inline double Rng::normal() {
  const std::uint64_t bits = next_u64();
  const int i = static_cast<int>(bits & 0xFF);  // layer: low 8 bits
  // signed uniform u in (-1, 1) from the top 53 bits: odd multiples of 2^-53
  const double u = static_cast<double>(static_cast<std::int64_t>((bits >> 10) | 1u) -
                                       (std::int64_t{1} << 53)) * 0x1.0p-53;
  const double au = u < 0.0 ? -u : u;
  if (au < detail::kZigK[i]) return u * detail::kZigX[i];  // inside the layer's core: 98.5% of draws
  return normal_slow(bits);
}

}  // namespace navmc::sim
