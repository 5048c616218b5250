// The grid deformer the moving-grid method uses (moved_grid, wall_motion.hpp) with deforming walls:
// the prescribed camber and bending modes on the airfoil C grid and the AGARD 445.6 modes on the
// case's wing grid. On the deformed grid both sides of every connection (the wake cut, the tip
// sheet) stay bit-identical, far-field nodes do not move, symmetry-plane nodes stay in the plane,
// every volume stays positive up to the stated amplitude, and a uniform flow (far field on the
// wall too) stays uniform to round-off, also while the grid moves (the discrete GCL on the
// deformer's own grids).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/cgrid.hpp"
#include "../support/uniform.hpp"
#include "coupling/modal_wall.hpp"
#include "gridgen/airfoil.hpp"
#include "io/case_setup.hpp"
#include "mesh/metrics.hpp"
#include "motion/wall_motion.hpp"
#include "unsteady/unsteady.hpp"

using namespace sg;
using namespace sg::testing;

namespace {

// Largest |x' − x| over the nodes of `base` and `moved`.
real max_motion(const Grid& base, const Grid& moved) {
  real m = 0;
  for (std::size_t b = 0; b < base.blocks.size(); ++b)
    for (std::size_t n = 0; n < base.blocks[b].nodes.size(); ++n)
      m = std::max(m, norm(moved.blocks[b].nodes[n] - base.blocks[b].nodes[n]));
  return m;
}

// Every node of a connection range coincides bit for bit with its partner; every far-field node
// is where it was. Returns the number of connection nodes compared.
long check_topology(const Grid& base, const Grid& moved) {
  long compared = 0;
  for (const Connection& c : moved.connections) {
    const Block &a = moved.blocks[c.block_a], &b = moved.blocks[c.block_b];
    for (int k = c.range_a.begin.k; k <= c.range_a.end.k; ++k)
      for (int j = c.range_a.begin.j; j <= c.range_a.end.j; ++j)
        for (int i = c.range_a.begin.i; i <= c.range_a.end.i; ++i) {
          const Index3 q = map_node(c, {i, j, k});
          const Vec3 xa = a.node(i, j, k), xb = b.node(q.i, q.j, q.k);
          EXPECT_TRUE(xa.x == xb.x && xa.y == xb.y && xa.z == xb.z)
              << c.name << " node (" << i << ", " << j << ", " << k << ")";
          ++compared;
        }
  }
  for (const BoundaryPatch& p : base.patches) {
    if (p.type == BcType::Symmetry) {  // nodes stay in the (planar) symmetry plane, bit for bit
      const Block& b = base.blocks[p.block];
      const Vec3 S = face_area(b, side_dir(p.range.side(b)), p.range.begin);
      for (int k = p.range.begin.k; k <= p.range.end.k; ++k)
        for (int j = p.range.begin.j; j <= p.range.end.j; ++j)
          for (int i = p.range.begin.i; i <= p.range.end.i; ++i)
            EXPECT_EQ(dot(moved.blocks[p.block].node(i, j, k) - b.node(i, j, k), S), 0.0)
                << p.name << " node (" << i << ", " << j << ", " << k << ") left the plane";
    }
    if (p.type != BcType::Farfield) continue;
    for (int k = p.range.begin.k; k <= p.range.end.k; ++k)
      for (int j = p.range.begin.j; j <= p.range.end.j; ++j)
        for (int i = p.range.begin.i; i <= p.range.end.i; ++i) {
          const Vec3 x0 = base.blocks[p.block].node(i, j, k),
                     x = moved.blocks[p.block].node(i, j, k);
          EXPECT_TRUE(x.x == x0.x && x.y == x0.y && x.z == x0.z)
              << p.name << " node (" << i << ", " << j << ", " << k << ") moved";
        }
  }
  return compared;
}

// The smallest cell volume of a grid relative to that of the base grid's same cell.
real min_volume_ratio(const Grid& base, const Grid& moved) {
  real r = 1e300;
  for (std::size_t b = 0; b < base.blocks.size(); ++b) {
    const BlockGeometry g0 = compute_geometry(base.blocks[b], "base");
    const Block& m = moved.blocks[b];
    const Index3 n = m.cells;
    for (int k = 0; k < n.k; ++k)
      for (int j = 0; j < n.j; ++j)
        for (int i = 0; i < n.i; ++i) {
          Vec3 x[8];
          for (int c = 0; c < 8; ++c) x[c] = m.node(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
          r = std::min(r, hex_volume(x) / g0.vol[g0.lay.idx(i, j, k)]);
        }
  }
  return r;
}

// The grid with every wall patch turned into far field: a uniform free stream is then a solution.
Grid walls_to_farfield(Grid g) {
  for (auto& p : g.patches)
    if (p.type == BcType::Wall) p.type = BcType::Farfield;
  return g;
}

// Uniform flow on the moving, deforming grids given by `grid_at` (walls as far field): five dual-
// time steps (BDF1, then BDF2) keep it uniform to round-off.
void expect_uniform_flow_preserved(const Grid& base, const GridAtTime& grid_at, real mach,
                                   real omega) {
  const Grid open = walls_to_farfield(base);
  FlowParams fp;
  fp.inf = freestream(mach, 2, 0, fp.gas);
  Multigrid mg(open, "deformed", fp, RkParams{}, {2, 2});
  PrescribedMotion clock;  // only the period of the steps
  clock.omega = omega;
  UnsteadyParams up;
  up.steps_per_period = 8;
  up.inner_cycles = 3;
  up.inner_drop = 99;
  up.force_tol = 0;
  UnsteadySolver s(mg, open, fp, ReferenceValues{}, clock, up,
                   [&](real t) { return walls_to_farfield(grid_at(t)); });
  for (int n = 0; n < 5; ++n) s.step();
  EXPECT_LE(max_deviation(mg, fp), 1e-12);
}

PrescribedMotion mode_motion(const std::string& mode, real amp) {
  PrescribedMotion m;
  m.omega = 0.5;
  m.mode = mode;
  m.mode_amp = amp;
  m.pivot = {0.35, 0, 0};
  return m;
}

}  // namespace

TEST(Deformer, CGridCamberAndBendingModes) {
  // Stated amplitudes: a₀ = 0.05 chord for camber (the trailing edge moves 0.033 chord) and 0.1
  // for bending (the trailing edge moves 0.042 chord). The smallest volume ratio falls linearly
  // with a₀ (measured: 0.91, 0.82, 0.64, 0.27, −0.46 for camber at a₀ = 0.05 … 0.8; 0.50 and
  // 0.0007 for bending at 1.6 and 3.2): cells fold near a₀ = 0.55 (camber) and 3.2 (bending).
  const Grid base = gridgen::make_airfoil_cgrid(small_cgrid());
  for (const auto& [mode, amp] : {std::pair{"camber", 0.05}, std::pair{"bending", 0.1}}) {
    const PrescribedMotion m = mode_motion(mode, amp);
    const real t_peak = 0.5 * M_PI / m.omega;  // a(t) = a₀
    const Grid moved = moved_grid(base, m, t_peak);
    const real r = min_volume_ratio(base, moved);
    std::printf("  %s a0 = %.2f: largest node motion %.4f chord, smallest volume ratio %.3f\n",
                mode, amp, max_motion(base, moved), r);
    EXPECT_GT(max_motion(base, moved), 0.3 * amp);
    EXPECT_GT(check_topology(base, moved), 0);
    EXPECT_GT(r, 0.0);
    expect_uniform_flow_preserved(
        base, [&](real t) { return moved_grid(base, m, t); }, 0.6, m.omega);
  }
}

TEST(Deformer, WingGridAgardModes) {
  // The case's wing grid (80 × 16 × 24 cells) and the Yates modes of data/agard445_modes through
  // the coupling's thin-plate spline: each mode alone at the stated amplitude, its largest wall
  // displacement 0.1 root chord (56 mm; a flutter run moves the tip by millimetres). Measured at
  // 2, 4, 8 and 16 times that, the first cells fold with mode 2 near 0.69 m (12 times).
  const CaseConfig c = load_case(std::string(STILLGRID_SOURCE_DIR) + "/cases/agard445");
  const Grid base = make_case_grid(c);
  const AeroelasticSetup ae = make_aeroelastic(c);
  FlowParams fp;
  const Level fine = make_fine_level(base, "wing", fp.inf, fp.gas);
  structure::TpsOptions tps;
  tps.plane_axes = {0, 2};
  const int n = int(ae.model.modes.size());
  const real target = 0.1 * c.reference.length;
  for (int mode = 0; mode < n; ++mode) {
    auto wall_for = [&](real xi) {
      structure::ModalState s{std::vector<real>(n, 0.0), std::vector<real>(n, 0.0)};
      s.xi[mode] = xi;
      return coupling::ModalWall(ae.model, base, fine, ae.scales, s, tps);
    };
    const real unit = max_motion(base, moved_grid(base, wall_for(1.0).motion()));
    const real xi = target / unit;
    const Grid moved = moved_grid(base, wall_for(xi).motion());
    const real r = min_volume_ratio(base, moved);
    std::printf(
        "  mode %d: xi = %.4g for a largest displacement of %.4f m, smallest volume ratio "
        "%.3f\n",
        mode + 1, xi, max_motion(base, moved), r);
    EXPECT_GT(check_topology(base, moved), 0);
    EXPECT_GT(r, 0.0) << "mode " << mode + 1;
    if (mode == 0)  // the first bending mode, moving: its sine in time as the amplitude
      expect_uniform_flow_preserved(
          base, [&](real t) { return moved_grid(base, wall_for(xi * std::sin(0.5 * t)).motion()); },
          0.9, 0.5);
  }
}
