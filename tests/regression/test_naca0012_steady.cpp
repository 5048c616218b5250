// Steady NACA 0012 on a small built-in C grid: symmetry of the lift at α = 0, and a regression of
// the loads of the default case's settings on a coarse grid against stored values.
#include <gtest/gtest.h>

#include <cmath>

#include "io/case_setup.hpp"
#include "solver/multigrid.hpp"

using namespace sg;

namespace {

struct Outcome {
  SteadyResult result;
  Forces forces;
};

Outcome run_case(const std::vector<std::string>& overrides) {
  const CaseConfig c = load_case(STILLGRID_SOURCE_DIR "/cases/naca0012_steady", overrides);
  std::string src;
  const Grid g = make_case_grid(c, &src);
  const FlowParams fp = make_flow_params(c);
  Multigrid mg(g, src, fp, c.rk, {c.multigrid.levels, c.multigrid.cycle == "W" ? 2 : 1});
  mg.set_reference(make_reference(c));
  Outcome r;
  r.result = run_steady(
      mg.fine(), fp, make_reference(c), c.steady, [&] { return mg.cycle(); }, nullptr);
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

// Stored values from `build/stillgrid run cases/naca0012_steady --set grid.ni=96 --set grid.nj=24
// --set multigrid.levels=3 --set solver.max_cycles=300 --set solver.residual_drop=8` (2026-12-13;
// see docs/validation.md for the grid study). Tolerances: the loads of a run converged by > 6
// orders change by < 1e-6 with the thread count and compiler reassociation; a change of the
// discretisation moves them by far more.
TEST(Naca0012, SteadyTransonicRegression) {
  const Outcome r = run_case({"grid.ni=96", "grid.nj=24", "multigrid.levels=3",
                              "solver.max_cycles=300", "solver.residual_drop=8"});
  EXPECT_GT(r.result.drop, 6.0);
  const real CL = 0.342018930, CD = 0.023053079, CM = -0.033348925;
  EXPECT_NEAR(r.forces.CL, CL, 1e-6);
  EXPECT_NEAR(r.forces.CD, CD, 1e-6);
  EXPECT_NEAR(r.forces.CM, CM, 1e-6);
}
