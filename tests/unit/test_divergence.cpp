// The divergence guard: a run made to diverge stops within a cycle of the first unphysical state,
// naming the block, the cell and its position.
#include <gtest/gtest.h>

#include "../support/grids.hpp"
#include "core/error.hpp"
#include "solver/multigrid.hpp"
#include "solver/steady.hpp"

using namespace sg;

TEST(DivergenceGuard, NamesBlockCellAndPosition) {
  const Grid g = sg::testing::bump_channel(32, 16, 0.1);
  FlowParams fp;
  fp.inf = freestream(0.8, 0, 0, fp.gas);
  RkParams rk;
  rk.cfl = 40;  // far beyond the stability limit, no smoothing
  rk.smoothing = false;
  Multigrid mg(g, "bump", fp, rk, {1, 2});
  SteadyParams sp;
  sp.max_cycles = 500;
  int cycles = 0;
  try {
    run_steady(
        mg.fine(), fp, ReferenceValues{}, sp,
        [&] {
          ++cycles;
          return mg.cycle();
        },
        nullptr);
    FAIL() << "no divergence detected";
  } catch (const DivergenceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("block 1 cell ("), std::string::npos) << m;
    EXPECT_NE(m.find(") at ("), std::string::npos) << m;
    EXPECT_LT(cycles, 500);
  }
}
