#include "app/run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/case_setup.hpp"
#include "io/files.hpp"
#include "io/output.hpp"
#include "solver/multigrid.hpp"

namespace sg::app {

namespace {

// Live residual monitor: one line every N cycles with an estimate of the remaining time from the
// observed convergence rate (orders per second), capped by the cycle limit.
class Monitor {
 public:
  Monitor(int every, bool quiet) : every_(every), quiet_(quiet) {}
  void operator()(const CycleRecord& r, const SteadyParams& sp) {
    if (quiet_) return;
    if (r.cycle == 1)
      fmt::print("{:>7} {:>12} {:>7} {:>12} {:>12} {:>12} {:>9} {:>9}\n", "cycle", "residual",
                 "orders", "CL", "CD", "CM", "elapsed", "remain");
    if (r.cycle % every_ != 0 && r.cycle != 1 && r.drop < sp.residual_drop) return;
    const real per_cycle = r.seconds / r.cycle;
    real remain = per_cycle * (sp.max_cycles - r.cycle);
    if (r.drop > 0.5) remain = std::min(remain, r.seconds * (sp.residual_drop - r.drop) / r.drop);
    fmt::print("{:>7} {:>12.4e} {:>7.2f} {:>12.6f} {:>12.6f} {:>12.6f} {:>8.1f}s {:>8.1f}s\n",
               r.cycle, r.residual, r.drop, r.forces.CL, r.forces.CD, r.forces.CM, r.seconds,
               std::max(real(0), remain));
    std::fflush(stdout);
  }

 private:
  int every_;
  bool quiet_;
};

}  // namespace

int run_case(const RunOptions& o) {
  const CaseConfig c = load_case(o.case_path, o.overrides);
  const std::string out = o.output.empty() ? "results/" + c.name : o.output;
  prepare_output_dir(out);
  std::string source;
  const Grid grid = make_case_grid(c, &source);
  const FlowParams fp = make_flow_params(c);
  const ReferenceValues ref = make_reference(c);

  Multigrid mg(grid, source, fp, c.rk, {c.multigrid.levels, c.multigrid.cycle == "W" ? 2 : 1});
  if (!o.quiet)
    fmt::print("stillgrid: case {} — {} blocks, {} cells, M = {}, alpha = {} deg, {} level(s), "
               "{} thread(s)\n",
               c.name, grid.blocks.size(), grid.cell_count(), c.flow.mach, c.flow.alpha_deg,
               mg.levels(), par::threads());

  Monitor monitor(c.output.monitor_every, o.quiet);
  SteadyResult res;
  std::string failure;
  int code = 0;
  try {
    res = run_steady(mg.fine(), fp, ref, c.steady, [&] { return mg.cycle(); },
                     [&](const CycleRecord& r, const SteadyParams& sp) { monitor(r, sp); });
    code = res.converged ? 0 : 2;
  } catch (const DivergenceError& e) {
    failure = e.what();
    code = 3;
  }
  const Forces f = res.history.empty() ? Forces{} : res.history.back().forces;
  nlohmann::json s;
  s["case"] = c.name;
  s["mach"] = c.flow.mach;
  s["alpha_deg"] = c.flow.alpha_deg;
  s["CL"] = f.CL;
  s["CD"] = f.CD;
  s["CM"] = f.CM;
  s["cycles"] = res.cycles;
  s["residual_drop_orders"] = res.drop;
  s["converged"] = res.converged;
  s["wall_seconds"] = res.seconds;
  s["cells"] = grid.cell_count();
  s["threads"] = par::threads();
  s["multigrid_levels"] = mg.levels();
  s["memory_bytes_per_cell"] = mg.memory_bytes() / double(grid.cell_count());
  if (!failure.empty()) s["failure"] = failure;
  write_history_csv(out + "/history.csv", res.history);
  if (code != 3) {
    write_surface_csv(out + "/surface.csv", wall_surface(mg.fine(), fp));
    if (c.output.cgns) write_solution_cgns(out + "/solution.cgns", grid, mg.fine(), fp);
  }
  write_json(out + "/summary.json", s);  // last: its presence marks a finished run
  if (!o.quiet) {
    if (code == 3) fmt::print(stderr, "stillgrid: {}\n", failure);
    fmt::print("{}: CL = {:.6f}, CD = {:.6f}, CM = {:.6f} after {} cycles ({:.2f} orders, "
               "{:.1f} s); results in {}\n",
               res.converged ? "converged" : "NOT converged", f.CL, f.CD, f.CM, res.cycles,
               res.drop, res.seconds, out);
  }
  return code;
}

}  // namespace sg::app
