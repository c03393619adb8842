#include "nav/core/cpu.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace navmc::nav::cpu {
namespace {

Simd detect() {
#if defined(__AVX2__)
  return Simd::avx2;  // the build's own target has it (NAVMC_NATIVE on an AVX2 machine)
#elif defined(NAVMC_DISPATCH_AVX2)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") == 0) return Simd::baseline;
  const char* env = std::getenv("NAVMC_SIMD");
  if (env && std::strcmp(env, "baseline") == 0) return Simd::baseline;
  return Simd::avx2;
#else
  return Simd::baseline;
#endif
}

const Simd kDetected = detect();
std::atomic<Simd> g_level{kDetected};

}  // namespace

Simd simd() { return g_level.load(std::memory_order_relaxed); }

void limit_simd(Simd level) {
  g_level.store(level == Simd::baseline ? Simd::baseline : kDetected, std::memory_order_relaxed);
}

const char* simd_name(Simd level) { return level == Simd::avx2 ? "avx2" : "baseline"; }

}  // namespace navmc::nav::cpu
