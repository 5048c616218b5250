// The one loop dispatcher. Kernels are lambdas f(i, j, k) over an index box; only this file names
// OpenMP, so an accelerator backend replaces it without touching the physics.
// Static scheduling over (k, j) lines: each thread writes disjoint data, results do not depend on
// the thread count.
#pragma once
#include <omp.h>

#include <vector>

#include "core/types.hpp"

// Kernel lambdas marked SG_INLINE are inlined into the dispatcher's loop, so the loop over i is
// one piece of straight code the compiler can vectorise.
#define SG_INLINE __attribute__((always_inline))
// A loop whose iterations are independent (vectorisation hint).
#define SG_SIMD _Pragma("omp simd")
// The same for loops whose bodies hold small aggregates (State, Vec3): GCC turns the privates of
// an `omp simd` loop into "simd arrays" and then gives up on such a body (GCC 12: "no vectype"),
// while the plain vectoriser, told the iterations are independent, scalarises and vectorises it.
#if defined(__clang__)
#define SG_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#else
#define SG_IVDEP _Pragma("GCC ivdep")
#endif

namespace sg::par {

// Loops with fewer points than this run on the calling thread: opening a parallel region and
// its barrier cost more than such a loop (the coarse multigrid levels, a 2D grid's boundary).
inline constexpr long kMinParallelPoints = 4096;

inline int threads() {
  return omp_get_max_threads();
}

// Sets the number of threads of the parallel loops: for the bench, to time one thread against
// all of them, and for the tests that check that results do not depend on it.
inline void set_threads(int n) {
  omp_set_num_threads(n);
}

// How many threads a loop of `points` loop points runs on.
inline int workers(long points) {
  return points > kMinParallelPoints ? threads() : 1;
}

// Half-open box [lo, hi) of indices.
struct Box {
  Index3 lo, hi;
  constexpr long count() const {
    return hi.i <= lo.i || hi.j <= lo.j || hi.k <= lo.k
               ? 0
               : long(hi.i - lo.i) * (hi.j - lo.j) * (hi.k - lo.k);
  }
};

template <class F>
void for_each(const Box& b, F&& f) {
  const int nj = b.hi.j - b.lo.j, nk = b.hi.k - b.lo.k;
  const int lines = nj * nk;
#pragma omp parallel for schedule(static) if (lines > 1 && b.count() > kMinParallelPoints)
  for (int line = 0; line < lines; ++line) {
    const int j = b.lo.j + line % nj, k = b.lo.k + line / nj;
#pragma omp simd
    for (int i = b.lo.i; i < b.hi.i; ++i) f(i, j, k);
  }
}

// Calls f(c) for every flat index c in [0, n) (whole-array sweeps).
template <class F>
void for_range(long n, F&& f) {
#pragma omp parallel for simd schedule(static) if (n > kMinParallelPoints)
  for (long c = 0; c < n; ++c) f(c);
}

// Calls f(line_index) for n independent lines (e.g. tridiagonal solves) that hold `points` loop
// points together.
template <class F>
void for_lines(int n, long points, F&& f) {
#pragma omp parallel for schedule(static) if (n > 1 && points > kMinParallelPoints)
  for (int l = 0; l < n; ++l) f(l);
}

// Deterministic reduction: per-line partial sums combined in a fixed order, so the sum does not
// depend on the number of threads.
template <class T, class F>
T sum_lines(int n, long points, F&& f) {
  std::vector<T> part(n);
#pragma omp parallel for schedule(static) if (n > 1 && points > kMinParallelPoints)
  for (int l = 0; l < n; ++l) part[l] = f(l);
  T s{};
  for (const T& p : part) s += p;
  return s;
}

}  // namespace sg::par
