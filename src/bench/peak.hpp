// Peak double-precision flop rate of this machine for `stillgrid bench`: the compute ceiling of
// the roofline, beside the triad's memory ceiling. peak.cpp is compiled for the same instruction
// set as the flow solver (STILLGRID_NATIVE) and, unlike the solver, with contraction into fused
// multiply-adds, so it measures what the cores can do, not what the solver's code does.
#pragma once

namespace sg::bench {

struct PeakFlops {
  double gflops = 0;     // 10⁹ flop/s, a fused multiply-add counted as two flops
  const char* isa = "";  // the vector width and kind of instruction it was measured with
  int lanes = 0;         // doubles per vector
};

// Best of `reps` timed runs, on `threads` threads, each running 16 independent chains of
// x ← a·x + b in registers (enough in flight to cover the latency of the FMA units).
PeakFlops peak_flops(int threads, int reps);

}  // namespace sg::bench
