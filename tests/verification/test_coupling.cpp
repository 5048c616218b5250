// The aeroelastic coupling on a typical section (an airfoil slab on plunge and pitch springs, as a
// two-mode modal model): the coupled BDF2 scheme is second order in time with either wall
// method, and a structure at rest in a symmetric flow leaves the steady solution as it is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/cgrid.hpp"
#include "coupling/modal_wall.hpp"
#include "gridgen/airfoil.hpp"

using namespace sg;
using namespace sg::coupling;
using sg::testing::small_cgrid;

namespace {

// Plunge h (shape ŷ) and pitch θ about x = 0.2 (shape −(x − 0.2) ŷ, nose up positive) of a 1 m
// chord, 1 m span section: mass ratio m/(πρb²) = 100, r_α² = 0.25 b², ω_h = ω_α/2, k_α = 0.2 at
// U = 170 m/s (M = 0.5, a∞ = 340 m/s). The elastic axis ahead of the aerodynamic centre keeps the
// section free of static divergence.
structure::ModalModel typical_section() {
  structure::ModalModel m;
  for (double z : {0.0, 0.5, 1.0})
    for (double x : {0.0, 0.5, 1.0}) m.nodes.push_back({x, 0, z});
  const double rho = 1.225, b = 0.5, mass = 100 * M_PI * rho * b * b;
  const double omega_a = 0.2 * 170 / b;
  structure::Mode h{"plunge", 0.5 * omega_a / (2 * M_PI), mass, 0.0, {}};
  structure::Mode a{"pitch", omega_a / (2 * M_PI), mass * 0.25 * b * b, 0.0, {}};
  for (const Vec3& x : m.nodes) {
    h.shape.push_back({0, 1, 0});
    a.shape.push_back({0, -(x.x - 0.2), 0});
  }
  m.modes = {h, a};
  return m;
}

const FlowScales kScales{1.0, 1.225, 340.0};

structure::TpsOptions planform() {
  structure::TpsOptions o;
  o.plane_axes = {0, 2};
  return o;
}

void converge(Multigrid& mg, const FlowParams& fp) {
  SteadyParams sp;
  sp.max_cycles = 400;
  sp.residual_drop = 11;
  run_steady(
      mg.fine(), fp, ReferenceValues{}, sp, [&] { return mg.cycle(); }, nullptr);
}

// ξ at t_end = 12 flow time units (about 0.4 pitch periods) after a plunge release from rest.
std::vector<real> release(WallMethod method, int steps) {
  const Grid g = gridgen::make_airfoil_cgrid(small_cgrid());
  FlowParams fp;
  fp.inf = freestream(0.5, 0.0, 0, fp.gas);
  Multigrid mg(g, "c", fp, RkParams{}, {3, 2});
  converge(mg, fp);
  structure::ModalState start{{0.01, 0.0}, {0.0, 0.0}};  // h = 1 cm, at rest: a smooth start
  ModalWall wall(typical_section(), g, mg.fine(), kScales, start, planform());
  UnsteadyParams up;
  up.method = method;
  up.dt = 12.0 / steps;
  up.inner_cycles = 300;
  up.inner_drop = 8;
  up.force_tol = 0;
  up.structure_tol = 1e-10;
  UnsteadySolver s(mg, g, fp, ReferenceValues{}, wall, up);
  for (int n = 0; n < steps; ++n) s.step();
  return wall.integrator().state().xi;
}

void expect_second_order(WallMethod method) {
  std::vector<std::vector<real>> xi;
  // 16, 32, 64 steps: at 8 steps (1.5 flow units, 0.15 of a plunge period) the start-up is not
  // yet resolved and the observed order of mode 1 is 1.1-1.2, at 16 → 32 → 64 it is 1.7 and
  // mode 2's 1.9 (transpiration).
  for (int steps : {16, 32, 64}) xi.push_back(release(method, steps));
  for (int m = 0; m < 2; ++m) {
    const real p = std::log2((xi[0][m] - xi[1][m]) / (xi[1][m] - xi[2][m]));
    std::printf("mode %d: xi(t_end) = %.10e %.10e %.10e, observed order %.2f\n", m + 1, xi[0][m],
                xi[1][m], xi[2][m], p);
    EXPECT_GT(p, 1.6) << "mode " << m + 1;
    EXPECT_LT(p, 2.4) << "mode " << m + 1;
  }
  // The flow couples the modes: the pitch, released at zero, has been driven.
  EXPECT_GT(std::abs(xi[2][1]), 1e-6);
}

}  // namespace

TEST(Coupling, SecondOrderInTimeTranspiration) {
  expect_second_order(WallMethod::Transpiration);
}

TEST(Coupling, SecondOrderInTimeMovingGrid) {
  expect_second_order(WallMethod::MovingGrid);
}

TEST(Coupling, StructureAtRestKeepsSteadySolution) {
  // Symmetric section at α = 0 (a mirror-symmetric grid): the loads on both modes vanish to
  // round-off, so the structure stays at rest and the transpiration wall with zero amplitude is
  // the slip wall: the flow is that of the same dual-time steps with no motion at all.
  const Grid g = gridgen::make_airfoil_cgrid(small_cgrid());
  FlowParams fp;
  fp.inf = freestream(0.5, 0.0, 0, fp.gas);
  UnsteadyParams up;
  up.method = WallMethod::Transpiration;
  up.dt = 1.0;
  up.inner_cycles = 10;
  up.inner_drop = 99;  // exactly 10 inner cycles in both runs
  up.force_tol = 0;
  Multigrid a(g, "c", fp, RkParams{}, {3, 2});
  converge(a, fp);
  Multigrid b = a;
  ModalWall wall(typical_section(), g, a.fine(), kScales, {{0, 0}, {0, 0}}, planform());
  UnsteadySolver coupled(a, g, fp, ReferenceValues{}, wall, up);
  PrescribedMotion none;
  none.omega = 1;
  UnsteadySolver still(b, g, fp, ReferenceValues{}, none, up);
  for (int n = 0; n < 5; ++n) {
    coupled.step();
    still.step();
  }
  for (real xi : wall.integrator().state().xi) EXPECT_LT(std::abs(xi), 1e-12);
  real worst = 0;
  const Field &wa = a.fine().blocks[0].W, &wb = b.fine().blocks[0].W;
  for (int q = 0; q < NVAR; ++q)
    for (std::size_t c = 0; c < wa.c[q].size(); ++c)
      worst = std::max(worst, std::abs(wa.c[q][c] - wb.c[q][c]));
  EXPECT_LT(worst, 1e-12);
}
