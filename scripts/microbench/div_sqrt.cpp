// Issue rate of one AVX-512 instruction kind on this CPU: eight independent chains of vdivpd,
// vsqrtpd or vmulpd on eight doubles each, ns per instruction (docs/performance.md).
//   g++ -O2 -march=native scripts/microbench/div_sqrt.cpp -o /tmp/div_sqrt && /tmp/div_sqrt
#include <immintrin.h>

#include <chrono>
#include <cstdio>

template <class Op>
double ns_per_instruction(Op op) {
  const long n = 200000000;
  __m512d a[8];
  for (int c = 0; c < 8; ++c) a[c] = _mm512_set1_pd(1.5 + c);
  const auto t0 = std::chrono::steady_clock::now();
  for (long r = 0; r < n / 8; ++r) {
    a[0] = op(a[0]), a[1] = op(a[1]), a[2] = op(a[2]), a[3] = op(a[3]);
    a[4] = op(a[4]), a[5] = op(a[5]), a[6] = op(a[6]), a[7] = op(a[7]);
  }
  const double s =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  double sum = 0;
  for (auto& v : a) sum += _mm512_reduce_add_pd(v);
  std::fprintf(stderr, "(checksum %g)\n", sum);
  return s / n;
}

int main() {
  const __m512d x = _mm512_set1_pd(3.0), b = _mm512_set1_pd(1.0000001);
  const double div = ns_per_instruction([&](__m512d v) { return _mm512_div_pd(x, v); });
  const double sqrt = ns_per_instruction([](__m512d v) { return _mm512_sqrt_pd(v); });
  const double mul = ns_per_instruction([&](__m512d v) { return _mm512_mul_pd(v, b); });
  std::printf("ns per instruction of 8 doubles: vdivpd %.3f, vsqrtpd %.3f, vmulpd %.3f\n", div,
              sqrt, mul);
}
