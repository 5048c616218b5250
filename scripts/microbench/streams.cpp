// Read bandwidth of one thread over N arrays at once, taken line by line (64 doubles of each
// array in turn, as the residual march takes its i lines): how the rate falls as the number of
// concurrent streams grows (docs/performance.md).
//   g++ -O3 -march=native -fopenmp scripts/microbench/streams.cpp -o /tmp/streams && /tmp/streams
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

int main() {
  const long n = 1L << 21;  // 16 MiB per array
  for (int arrays : {2, 4, 8, 12, 16, 20, 24, 32, 40}) {
    std::vector<std::vector<double>> a(arrays, std::vector<double>(n, 1.0));
    double best = 1e30, s = 0;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      for (long i0 = 0; i0 < n; i0 += 64)
        for (const auto& v : a) {
          const double* p = v.data() + i0;
#pragma omp simd reduction(+ : s)
          for (int i = 0; i < 64; ++i) s += p[i];
        }
      best = std::min(best,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("%2d streams: %5.1f GB/s (checksum %g)\n", arrays, arrays * n * 8 / best / 1e9, s);
  }
}
