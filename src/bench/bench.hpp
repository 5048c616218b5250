// `stillgrid bench`: what this machine can move (triad bandwidth), what one residual evaluation
// must move and does move (a byte and flop model of src/solver/operator.cpp), and what the solver
// achieves (ns per cell for the residual, an RK stage and a multigrid W-cycle, 1 and all threads),
// plus the check that results do not depend on the thread count. See docs/performance.md.
#pragma once
#include <string>
#include <vector>

namespace sg::bench {

struct BenchOptions {
  std::string json;      // also write the figures to this file ("" = table only)
  int cells = 0;         // cells per direction of the cubic test block (0: 100, or 64 for kernels)
  bool kernels = false;  // run the Google Benchmark kernel suite instead
  std::vector<std::string> benchmark_args;  // passed on to benchmark::Initialize (--kernels)
};

// Returns the process exit code (0, or 1 when the bench could not run).
int run_bench(const BenchOptions& o);

}  // namespace sg::bench
