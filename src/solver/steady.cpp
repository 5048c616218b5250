#include "solver/steady.hpp"

#include <chrono>
#include <cmath>

namespace sg {

SteadyResult run_steady(Level& fine, const FlowParams& fp, const ReferenceValues& ref,
                        const SteadyParams& sp, const CycleFn& cycle, const MonitorFn& monitor) {
  SteadyResult res;
  const auto t0 = std::chrono::steady_clock::now();
  real first = 0;
  for (int n = 1; n <= sp.max_cycles; ++n) {
    const real r = cycle();
    check_state(fine, fp.gas);
    if (n == 1) first = r;
    CycleRecord rec;
    rec.cycle = n;
    rec.residual = r;
    rec.drop = r > 0 && first > 0 ? std::log10(first / r) : 0;
    fill_ghosts(fine, fp);  // pressure of the updated state for the loads
    rec.forces = integrate_forces(fine, fp, ref);
    rec.seconds = std::chrono::duration<real>(std::chrono::steady_clock::now() - t0).count();
    res.history.push_back(rec);
    if (monitor) monitor(rec, sp);
    res.cycles = n;
    res.drop = rec.drop;
    if (rec.drop >= sp.residual_drop || r == 0) {
      res.converged = true;
      break;
    }
  }
  res.seconds = std::chrono::duration<real>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace sg
