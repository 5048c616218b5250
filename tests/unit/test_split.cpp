// Sub-blocks (mesh/split.hpp): a grid cut into sub-blocks is the same discrete problem. The
// residual of every cell is the same bits as on the uncut grid, for cuts through the wall, the
// wake cut, the far field and the tip of the wing, and a multigrid solve converges to the same
// loads.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "../support/cgrid.hpp"
#include "../support/wing.hpp"
#include "gridgen/airfoil.hpp"
#include "gridgen/wing.hpp"
#include "mesh/split.hpp"
#include "solver/multigrid.hpp"
#include "solver/operator.hpp"

using namespace sg;

namespace {

// A smooth non-uniform state as a function of position, so that the pressure switch, the
// limiters and the scaling all act, and a cell gets the same state on both grids.
State smooth_state(Vec3 x, const FlowParams& fp) {
  const real f = 1 + 0.2 * std::sin(0.7 * x.x + 0.3 * x.y) * std::cos(0.5 * x.z - 0.2 * x.x);
  Primitive s = fp.inf;
  s.rho *= f;
  s.p *= f * f;
  s.q.y += 0.1 * (f - 1);
  return to_conservative(s, fp.gas);
}

using Key = std::tuple<std::uint64_t, std::uint64_t, std::uint64_t>;

// Per interior cell, keyed by the bits of its centre: Rc and Rd after one evaluation.
std::vector<std::pair<Key, std::array<State, 2>>> residuals(const Grid& g, const FlowParams& fp) {
  Level lv = make_fine_level(g, "test", fp.inf, fp.gas);
  for (auto& b : lv.blocks) {
    const Layout& L = b.lay();
    for (int k = 0; k < L.n.k; ++k)
      for (int j = 0; j < L.n.j; ++j)
        for (int i = 0; i < L.n.i; ++i)
          b.W.set(L.idx(i, j, k), smooth_state(b.geo.centre[b.interior_index(i, j, k)], fp));
  }
  evaluate(lv, fp);
  std::vector<std::pair<Key, std::array<State, 2>>> out;
  for (std::size_t ib = 0; ib < lv.blocks.size(); ++ib) {
    const FlowBlock& b = lv.blocks[ib];
    const Layout& L = b.lay();
    for (int k = 0; k < L.n.k; ++k)
      for (int j = 0; j < L.n.j; ++j)
        for (int i = 0; i < L.n.i; ++i) {
          const Vec3 x = b.geo.centre[b.interior_index(i, j, k)];
          const long c = L.idx(i, j, k);
          out.push_back({{std::bit_cast<std::uint64_t>(x.x), std::bit_cast<std::uint64_t>(x.y),
                          std::bit_cast<std::uint64_t>(x.z)},
                         {lv.op[ib].Rc.at(c), lv.op[ib].Rd.at(c)}});
        }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

// The residuals of `cut` are those of `whole`, cell for cell and bit for bit.
void expect_same_residuals(const Grid& whole, const Grid& cut, const FlowParams& fp) {
  validate_topology(cut, "cut grid");
  EXPECT_EQ(cut.cell_count(), whole.cell_count());
  const auto a = residuals(whole, fp), b = residuals(cut, fp);
  ASSERT_EQ(a.size(), b.size());
  long differ = 0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    ASSERT_EQ(a[n].first, b[n].first) << "cell centres differ";
    for (int part = 0; part < 2; ++part)
      for (int q = 0; q < NVAR; ++q)
        if (std::bit_cast<std::uint64_t>(a[n].second[part][q]) !=
            std::bit_cast<std::uint64_t>(b[n].second[part][q]))
          ++differ;
  }
  EXPECT_EQ(differ, 0) << "of " << a.size() << " cells";
}

FlowParams params(real mach, real alpha) {
  FlowParams fp;
  fp.inf = freestream(mach, alpha, 0, fp.gas);
  fp.diss.kind = DissipationParams::Kind::Matrix;
  return fp;
}

}  // namespace

TEST(SplitBlock, CGridResidualIsTheSameBitsAcrossEveryKindOfCut) {
  const Grid g = gridgen::make_airfoil_cgrid(sg::testing::small_cgrid());
  const FlowParams fp = params(0.8, 1.25);
  const Block& b = g.blocks[0];
  // Along i through the lower wake branch, the trailing edge region and the wall; along j.
  for (auto [d, at] : {std::pair{0, 4}, std::pair{0, 16}, std::pair{0, b.cells.i / 2},
                       std::pair{0, b.cells.i - 20}, std::pair{1, 2}, std::pair{1, 8}}) {
    SCOPED_TRACE(::testing::Message() << "cut along "
                                      << "ijk"[d] << " at " << at);
    const Grid c = split_block(g, 0, d, at);
    ASSERT_EQ(c.blocks.size(), 2u);
    expect_same_residuals(g, c, fp);
  }
  // Many sub-blocks: cuts of cuts, every one a multiple of 4.
  const Grid many = split_blocks(g, g.cell_count() / 6, 4);
  EXPECT_GE(many.blocks.size(), 6u);
  for (const Block& s : many.blocks)
    for (int d = 0; d < 2; ++d) EXPECT_EQ(s.cells[d] % 4, 0) << s.name;
  expect_same_residuals(g, many, fp);
}

TEST(SplitBlock, WingResidualIsTheSameBitsWithSubBlocksAcrossTheTip) {
  const Grid g = gridgen::make_wing_grid(sg::testing::small_wing());
  const Grid many = split_blocks(g, g.cell_count() / 8, 2);
  EXPECT_GE(many.blocks.size(), 8u);
  expect_same_residuals(g, many, params(0.96, 1.0));
}

TEST(SplitBlock, MultigridOnSubBlocksConvergesToTheSameLoads) {
  // The residual smoothing and the multigrid transfers stop at block faces, so the path to
  // convergence differs, but the discrete problem does not: the converged loads agree.
  const Grid g = gridgen::make_airfoil_cgrid(sg::testing::small_cgrid());
  const Grid many = split_blocks(g, g.cell_count() / 4, 4);
  const FlowParams fp = params(0.5, 2.0);
  ReferenceValues ref;
  ref.area = g.blocks[0].node(0, 0, 1).z - g.blocks[0].node(0, 0, 0).z;
  std::vector<Forces> f;
  for (const Grid* grid : {&g, &many}) {
    Multigrid mg(*grid, "c", fp, RkParams{}, {3, 2});
    mg.set_reference(ref);
    real first = 0, last = 1;
    for (int n = 0; n < 400 && (n == 0 || last > 1e-10 * first); ++n) {
      last = mg.cycle();
      if (n == 0) first = last;
    }
    EXPECT_LT(last, 1e-9 * first) << grid->blocks.size() << " blocks";
    f.push_back(integrate_forces(mg.fine(), fp, ref));
  }
  EXPECT_NEAR(f[1].CL, f[0].CL, 1e-8);
  EXPECT_NEAR(f[1].CM, f[0].CM, 1e-8);
  EXPECT_NEAR(f[1].CD, f[0].CD, 1e-8);
}

TEST(SplitBlock, RefusesACutThatLeavesFewerThanTwoCells) {
  const Grid g = gridgen::make_airfoil_cgrid(sg::testing::small_cgrid());
  EXPECT_THROW(split_block(g, 0, 1, 1), std::logic_error);
  EXPECT_THROW(split_block(g, 0, 0, g.blocks[0].cells.i - 1), std::logic_error);
}
