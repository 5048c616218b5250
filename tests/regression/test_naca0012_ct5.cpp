// AGARD CT5 regression: the first physical steps of the pitching NACA 0012 with both wall
// methods, on a coarse grid, against stored values.
#include <gtest/gtest.h>

#include "io/case_setup.hpp"

using namespace sg;

namespace {

StepRecord fourth_step(const std::string& method) {
  const CaseConfig c =
      load_case(STILLGRID_SOURCE_DIR "/cases/naca0012_ct5",
                {"grid.ni=96", "grid.nj=24", "multigrid.levels=3", "solver.max_cycles=300",
                 "time.steps_per_period=24", "time.inner_cycles=15", "wall.method=" + method});
  std::string src;
  const Grid g = make_case_grid(c, &src);
  const FlowParams fp = make_flow_params(c);
  const ReferenceValues ref = make_reference(c);
  Multigrid mg(g, src, fp, c.rk, {c.multigrid.levels, 2});
  mg.set_reference(ref);
  run_steady(
      mg.fine(), fp, ref, c.steady, [&] { return mg.cycle(); }, nullptr);
  UnsteadySolver s(mg, g, fp, ref, make_motion(c, fp), c.time.params);
  StepRecord r;
  for (int n = 0; n < 4; ++n) r = s.step();
  return r;
}

}  // namespace

// Stored from `build/stillgrid run cases/naca0012_ct5 --set grid.ni=96 --set grid.nj=24
// --set multigrid.levels=3 --set solver.max_cycles=300 --set time.steps_per_period=24
// --set time.periods=1 --set time.inner_cycles=15 --set wall.method=<method>` (history.csv, step 4,
// commit 87bb81f, 2026-12-17: the inner iterations started from 2 W^n − W^(n−1)). Loads of
// capped inner iterations: a change of 1e-6 means the scheme changed.
TEST(Ct5, MovingGridFirstSteps) {
  const StepRecord r = fourth_step("moving-grid");
  EXPECT_NEAR(r.alpha_deg, 2.18972376, 1e-7);
  EXPECT_NEAR(r.forces.CL, 0.2866764741, 1e-6);
  EXPECT_NEAR(r.forces.CM, -0.0095293258, 1e-6);
}

TEST(Ct5, TranspirationFirstSteps) {
  const StepRecord r = fourth_step("transpiration");
  EXPECT_NEAR(r.forces.CL, 0.2978559958, 1e-6);
  EXPECT_NEAR(r.forces.CM, -0.0144660925, 1e-6);
}
