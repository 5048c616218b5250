#include "bench/peak.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace sg::bench {

namespace {

#if defined(__AVX512F__)
constexpr int kLanes = 8;
constexpr const char* kIsa = "AVX-512 FMA";
#elif defined(__AVX__) && defined(__FMA__)
constexpr int kLanes = 4;
constexpr const char* kIsa = "AVX2 FMA";
#elif defined(__AVX__)
constexpr int kLanes = 4;
constexpr const char* kIsa = "AVX multiply + add";
#else
constexpr int kLanes = 2;
constexpr const char* kIsa = "SSE2 multiply + add";
#endif
using Vec = double __attribute__((vector_size(8 * kLanes)));
constexpr int kChains = 16;
constexpr long kSteps = 1L << 25;

// kSteps steps of every chain; returns a sum of the final values, so that nothing is dead code.
// The multiplier 1 − 2⁻²⁰ and the small increment keep the values bounded and normal.
__attribute__((noinline)) double run_chains(double seed) {
  Vec x[kChains];
  for (int k = 0; k < kChains; ++k) x[k] = Vec{} + (seed + k);
  const Vec a = Vec{} + (1 - 0x1p-20), b = Vec{} + 0x1p-20;
  for (long n = 0; n < kSteps; ++n)
    for (int k = 0; k < kChains; ++k) x[k] = a * x[k] + b;
  double s = 0;
  for (int k = 0; k < kChains; ++k)
    for (int l = 0; l < kLanes; ++l) s += x[k][l];
  return s;
}

}  // namespace

PeakFlops peak_flops(int threads, int reps) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    double sum = 0;
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads) reduction(+ : sum)
    sum += run_chains(1 + omp_get_thread_num());
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!(sum > 0)) throw std::logic_error("peak_flops: wrong result");
    best = std::min(best, t);
  }
  const double flops = 2.0 * kLanes * kChains * double(kSteps) * threads;
  return {flops / best * 1e-9, kIsa, kLanes};
}

}  // namespace sg::bench
