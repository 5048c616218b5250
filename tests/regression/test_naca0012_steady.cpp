// Steady NACA 0012 on a small built-in C grid: symmetry of the lift at α = 0, and a regression of
// the loads of the default case's settings on a coarse grid against stored values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "io/case_setup.hpp"
#include "solver/multigrid.hpp"

using namespace sg;

namespace {

struct Outcome {
  SteadyResult result;
  Forces forces;
};

// The case as `stillgrid run` runs it: the full-multigrid start when the case asks for one, then
// the cycles.
Outcome run_case(const std::vector<std::string>& overrides) {
  const CaseConfig c = load_case(STILLGRID_SOURCE_DIR "/cases/naca0012_steady", overrides);
  std::string src;
  const Grid g = make_case_grid(c, &src);
  const FlowParams fp = make_flow_params(c);
  Multigrid mg(g, src, fp, c.rk, make_multigrid_params(c));
  mg.set_reference(make_reference(c));
  Outcome r;
  if (c.multigrid.fmg_cycles > 0)
    r.result.first_residual = mg.full_multigrid_start(c.multigrid.fmg_cycles);
  run_steady(
      r.result, mg.fine(), fp, make_reference(c), c.steady, [&] { return mg.cycle(); }, nullptr);
  r.forces = r.result.history.back().forces;
  return r;
}

}  // namespace

TEST(Naca0012, NoLiftAtZeroIncidenceOnSymmetricGrid) {
  for (const char* mach : {"0.5", "0.8"}) {
    const Outcome r =
        run_case({"grid.ni=96", "grid.nj=24", "multigrid.levels=3", "flow.alpha_deg=0",
                  std::string("flow.mach=") + mach, "solver.max_cycles=150"});
    EXPECT_LT(std::abs(r.forces.CL), 1e-10) << "M = " << mach;
    EXPECT_LT(std::abs(r.forces.CM), 1e-10) << "M = " << mach;
    EXPECT_GT(r.result.drop, 3.0);
  }
}

// The case's own settings on the finest grid of the family a test can afford (768 x 192, 147 456
// cells, 7 levels): the first W-cycles stay physical and drop the residual. Without the
// full-multigrid start (multigrid.fmg_cycles = 0) the impulsive start at the leading edge sends
// the first W-cycle to negative pressure there on level 1, at every CFL* >= 2.9 (issue 19).
TEST(Naca0012, DefaultSettingsStartOnFineGrid) {
  const Outcome r = run_case({"grid.ni=768", "grid.nj=192", "multigrid.levels=7",
                              "solver.max_cycles=3"});  // throws DivergenceError if it breaks
  ASSERT_EQ(r.result.cycles, 3);
  EXPECT_GT(r.result.drop, 2.5);
  EXPECT_GT(r.forces.CL, 0.3);
}

// Stored values from `build/stillgrid run cases/naca0012_steady --set grid.ni=96 --set grid.nj=24
// --set multigrid.levels=3 --set solver.max_cycles=300 --set solver.residual_drop=8` (commit
// 971fbb8, 2026-12-15,
// after the wake cut's first cells were limited to an aspect ratio of 30; see docs/validation.md
// for the grid study). Tolerances: the loads of a run converged by > 6
// orders change by < 1e-6 with the thread count and compiler reassociation; a change of the
// discretisation moves them by far more.
TEST(Naca0012, SteadyTransonicRegression) {
  const Outcome r = run_case({"grid.ni=96", "grid.nj=24", "multigrid.levels=3",
                              "solver.max_cycles=300", "solver.residual_drop=8"});
  EXPECT_GT(r.result.drop, 6.0);
  const real CL = 0.341852415, CD = 0.023017908, CM = -0.033229295;
  EXPECT_NEAR(r.forces.CL, CL, 1e-6);
  EXPECT_NEAR(r.forces.CD, CD, 1e-6);
  EXPECT_NEAR(r.forces.CM, CM, 1e-6);
}

// The convergence targets of the default case (issue 3), on its own grid and settings: 10 orders of
// the density residual in at most 120 W-cycles and CL within 0.1 % of its converged value from
// cycle 40 on. 116 cycles when this was written (docs/performance.md); a change of the scheme,
// the transfers or the grid that slows convergence fails here.
TEST(Naca0012, DefaultCaseConvergenceRate) {
  const Outcome r = run_case({});
  ASSERT_TRUE(r.result.converged);
  EXPECT_GE(r.result.drop, 10.0);
  EXPECT_LE(r.result.cycles, 120);
  const real cl = r.forces.CL;
  int settled = 0;  // the first cycle from which CL stays within 0.1 %
  for (std::size_t n = 0; n < r.result.history.size(); ++n)
    if (std::abs(r.result.history[n].forces.CL / cl - 1) > 1e-3) settled = int(n) + 2;
  EXPECT_LE(settled, 40);
  std::printf("default case: 10 orders in %d cycles, CL within 0.1%% from cycle %d\n",
              r.result.cycles, settled);
}
