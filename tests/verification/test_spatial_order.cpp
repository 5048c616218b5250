// Spatial order of accuracy of the flow operator: the truncation error of the residual for a smooth
// manufactured state on a sequence of curved, stretched grids (2D slab and 3D), refined by halving
// every cell in index space. With W the exact state at the cell centres,
//   τ_c = (R_c(W) − D_c(W)) / V_c − ∇·F(W)(x_c),
// ∇·F the exact divergence of the manufactured state (the source term an MMS run would add). The
// central flux is second order, the dissipation D = Λ(ε₂ΔW − ε₄Δ³W) vanishes at third order (ε₂
// ~ h² through the pressure switch, Δ³W ~ h³), so the full residual is second order. Errors are
// measured on the cells whose index-space centre lies in the middle half of each active
// direction, the same region on every grid and free of boundary-ghost influence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/grids.hpp"
#include "solver/operator.hpp"

using namespace sg;
using namespace sg::testing;

namespace {

// Non-uniform spacing on [0, 1]: the last cell is e^b times the first.
real stretch(real s, real b) {
  return std::expm1(b * s) / std::expm1(b);
}

// The manufactured state: subsonic (M ≈ 0.6), smooth, varying in every active direction.
Primitive exact(Vec3 x, bool three_d) {
  Primitive p;
  const real z = three_d ? x.z : 0;
  p.rho = 1 + 0.15 * std::sin(2 * x.x + x.y) + 0.1 * std::cos(1.5 * z - x.x);
  p.q = {0.5 + 0.1 * std::cos(x.x - 2 * x.y + z), 0.1 * std::sin(x.x + 1.5 * x.y),
         three_d ? 0.08 * std::cos(x.y + 2 * z) : 0};
  p.p = 1 / 1.4 + 0.05 * std::cos(x.x + 2 * x.y) + 0.04 * std::sin(2 * z + x.y);
  return p;
}

State physical_flux(Vec3 x, int d, bool three_d, const Gas& gas) {
  const State w = to_conservative(exact(x, three_d), gas);
  Vec3 e{};
  e[d] = 1;
  return flux(w, pressure(w, gas), e);
}

// ∇·F at x by fourth-order central differences (step 1e-3: error ~1e-13, far below τ).
State exact_divergence(Vec3 x, bool three_d, const Gas& gas) {
  const real h = 1e-3;
  State div;
  for (int d = 0; d < (three_d ? 3 : 2); ++d) {
    Vec3 e{};
    e[d] = h;
    const State f =
        (8.0 / (12 * h)) *
            (physical_flux(x + e, d, three_d, gas) - physical_flux(x - e, d, three_d, gas)) -
        (1.0 / (12 * h)) *
            (physical_flux(x + 2 * e, d, three_d, gas) - physical_flux(x - 2 * e, d, three_d, gas));
    div = div + f;
  }
  return div;
}

// A curved, sheared, stretched block: 2D slab (one cell in k between symmetry planes) or 3D.
Grid curved_grid(int n, bool three_d) {
  Grid g;
  const Index3 cells{n, n, three_d ? n : 1};
  g.blocks.push_back(mapped_block(cells, [&](real s, real t, real u) {
    const real S = stretch(s, 1.2), T = stretch(t, -0.9);
    if (!three_d) return Vec3{S + 0.1 * std::sin(3 * T), T + 0.15 * S * S, 0.1 * u};
    return curved_map(S, T, stretch(u, 0.8));
  }));
  for (int s = 0; s < 6; ++s) {
    const bool k_face = Side(s) == Side::KMin || Side(s) == Side::KMax;
    g.patches.push_back({0, whole_face(g.blocks[0], Side(s)),
                         k_face && !three_d ? BcType::Symmetry : BcType::Farfield, "bc"});
  }
  return g;
}

// RMS over the measuring region and components of the convective, dissipative and full
// truncation errors.
struct Errors {
  real convective = 0, dissipation = 0, full = 0;
};

Errors truncation_errors(int n, bool three_d, DissipationParams::Kind kind) {
  const Grid g = curved_grid(n, three_d);
  FlowParams fp;
  fp.inf = exact({0, 0, 0}, three_d);
  fp.diss.kind = kind;
  Level lv = make_fine_level(g, "mms", fp.inf, fp.gas);
  FlowBlock& b = lv.blocks[0];
  const Layout& L = b.lay();
  for (int k = 0; k < L.n.k; ++k)
    for (int j = 0; j < L.n.j; ++j)
      for (int i = 0; i < L.n.i; ++i)
        b.W.set(L.idx(i, j, k),
                to_conservative(exact(b.geo.centre[b.interior_index(i, j, k)], three_d), fp.gas));
  evaluate(lv, fp);
  auto inside = [](int c, int m) { return 4 * c + 2 >= m && 4 * c + 2 <= 3 * m; };
  Errors e;
  long count = 0;
  for (int k = 0; k < L.n.k; ++k)
    for (int j = 0; j < L.n.j; ++j)
      for (int i = 0; i < L.n.i; ++i) {
        if (!inside(i, n) || !inside(j, n) || (three_d && !inside(k, n))) continue;
        const long c = L.idx(i, j, k);
        const real v = b.geo.vol[c];
        const State div =
            exact_divergence(b.geo.centre[b.interior_index(i, j, k)], three_d, fp.gas);
        for (int q = 0; q < NVAR; ++q) {
          const real tc = lv.op[0].Rc.c[q][c] / v - div[q], td = lv.op[0].Rd.c[q][c] / v;
          e.convective += tc * tc;
          e.dissipation += td * td;
          e.full += (tc - td) * (tc - td);
        }
        ++count;
      }
  e.convective = std::sqrt(e.convective / count);
  e.dissipation = std::sqrt(e.dissipation / count);
  e.full = std::sqrt(e.full / count);
  return e;
}

// The band of the observed order of a second-order scheme; the dissipation must vanish faster.
constexpr real kOrderLow = 1.8, kOrderHigh = 2.3, kDissipationOrderLow = 2.6;

void check_orders(bool three_d, DissipationParams::Kind kind, const std::vector<int>& sizes) {
  std::vector<Errors> e;
  for (int n : sizes) e.push_back(truncation_errors(n, three_d, kind));
  const char* name = kind == DissipationParams::Kind::Scalar ? "scalar" : "matrix";
  for (std::size_t m = 0; m < sizes.size(); ++m)
    std::printf(
        "  %s %s, %3d cells/direction: |tau| convective %.3e, dissipation %.3e, full %.3e\n",
        three_d ? "3D" : "2D slab", name, sizes[m], e[m].convective, e[m].dissipation, e[m].full);
  for (std::size_t m = 1; m < sizes.size(); ++m) {
    const real r = std::log2(real(sizes[m]) / sizes[m - 1]);
    const real pc = std::log2(e[m - 1].convective / e[m].convective) / r;
    const real pd = std::log2(e[m - 1].dissipation / e[m].dissipation) / r;
    const real pf = std::log2(e[m - 1].full / e[m].full) / r;
    std::printf("  observed order %d -> %d: convective %.2f, dissipation %.2f, full %.2f\n",
                sizes[m - 1], sizes[m], pc, pd, pf);
    if (m + 1 < sizes.size()) continue;  // the bands hold on the finest pair
    EXPECT_GE(pc, kOrderLow);
    EXPECT_LE(pc, kOrderHigh);
    EXPECT_GE(pf, kOrderLow);
    EXPECT_LE(pf, kOrderHigh);
    EXPECT_GE(pd, kDissipationOrderLow);
  }
}

}  // namespace

TEST(SpatialOrder, Slab2DScalarDissipation) {
  check_orders(false, DissipationParams::Kind::Scalar, {16, 32, 64});
}

TEST(SpatialOrder, Slab2DMatrixDissipation) {
  check_orders(false, DissipationParams::Kind::Matrix, {16, 32, 64});
}

TEST(SpatialOrder, Curved3DScalarDissipation) {
  check_orders(true, DissipationParams::Kind::Scalar, {8, 16, 32});
}

TEST(SpatialOrder, Curved3DMatrixDissipation) {
  check_orders(true, DissipationParams::Kind::Matrix, {8, 16, 32});
}
