#include "solver/steady.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace sg {

SteadyResult run_steady(Level& fine, const FlowParams& fp, const ReferenceValues& ref,
                        const SteadyParams& sp, const CycleFn& cycle, const MonitorFn& monitor) {
  SteadyResult res;
  run_steady(res, fine, fp, ref, sp, cycle, monitor);
  return res;
}

void run_steady(SteadyResult& res, Level& fine, const FlowParams& fp, const ReferenceValues& ref,
                const SteadyParams& sp, const CycleFn& cycle, const MonitorFn& monitor,
                const CycleControl& control) {
  if (res.converged) return;
  res.stopped = false;
  // Elapsed time goes on from that of a restored run.
  const auto t0 = std::chrono::steady_clock::now() -
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<real>(res.seconds));
  auto elapsed = [&] {
    return std::chrono::duration<real>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int n = res.cycles + 1; n <= sp.max_cycles; ++n) {
    const real r = cycle();
    check_state(fine, fp.gas);
    if (n == 1 && res.first_residual == 0) res.first_residual = r;
    const real first = res.first_residual;
    CycleRecord rec;
    rec.cycle = n;
    rec.residual = r;
    rec.drop = r > 0 && first > 0 ? std::log10(first / r) : 0;
    rec.forces = integrate_forces(fine, fp, ref);
    rec.seconds = elapsed();
    res.history.push_back(rec);
    if (monitor) monitor(rec, sp);
    res.cycles = n;
    res.drop = rec.drop;
    res.seconds = rec.seconds;
    if (rec.drop >= sp.residual_drop || r == 0) {
      res.converged = true;
      break;
    }
    if (n < sp.max_cycles && control && !control(res)) {
      res.stopped = true;
      break;
    }
  }
  res.seconds = std::max(res.seconds, elapsed());
}

}  // namespace sg
