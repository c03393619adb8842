// Run-time choice of the instruction set for the kernels that have an AVX2
// build (nav/ins/error_model.hpp structured_predict / structured_congruence,
// nav/filter/kalman.hpp joseph_update, sim/random/rng.cpp Philox).
//
// The AVX2 builds are the same source compiled for the wider vectors
// (__attribute__((target("avx2"))), GCC / Clang on x86-64). They do the same
// IEEE operations in the same order: every kernel accumulates each element in
// a fixed order and vectorizes across independent elements only, AVX2 does
// not include FMA (so nothing is contracted), and nothing is compiled with
// -ffast-math. Results are therefore the same bits on every x86-64 CPU, with
// or without AVX2 (tests/app/test_engine.cpp: SimdPathDoesNotChangeABit).
#pragma once

namespace navmc::nav::cpu {

enum class Simd {
  baseline,  // the build's own target (x86-64: SSE2)
  avx2,      // 256-bit vectors, chosen when the CPU has AVX2
};

/// The instruction set the dispatched kernels use now: avx2 when the CPU has
/// it, unless the environment variable NAVMC_SIMD=baseline or limit_simd() says otherwise.
Simd simd();
/// Caps the dispatched instruction set (tests and benchmarks compare the paths).
void limit_simd(Simd level);
/// "baseline" or "avx2".
const char* simd_name(Simd level);

}  // namespace navmc::nav::cpu

// NAVMC_DISPATCH_AVX2: this compiler can build the AVX2 kernels and the
// build's own target does not already have AVX2 (then there is nothing to choose).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__AVX2__) && \
    !defined(NAVMC_NO_DISPATCH)
#define NAVMC_DISPATCH_AVX2 1
#endif
