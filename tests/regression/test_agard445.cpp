// AGARD 445.6 at M = 0.96 (cases/agard445, default grid): the steady start and three coupled
// steps of each wall method with the reference modes, against stored values. The tolerances are
// far above round-off and far below a change of the method (an error in the modal transfer, the
// units or the coupling moves ξ by percent).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "coupling/modal_wall.hpp"
#include "io/case_setup.hpp"

using namespace sg;

namespace {

struct Start {
  CaseConfig c;
  Grid grid;
  FlowParams fp;
  ReferenceValues ref;
  std::optional<Multigrid> steady;
};

// The converged steady flow of the case.
Start& start() {
  static Start s = [] {
    Start st;
    st.c = load_case(std::string(STILLGRID_SOURCE_DIR) + "/cases/agard445");
    st.grid = make_case_grid(st.c);
    st.fp = make_flow_params(st.c);
    st.ref = make_reference(st.c);
    st.steady.emplace(st.grid, "agard445", st.fp, st.c.rk, make_multigrid_params(st.c));
    st.steady->set_reference(st.ref);
    const SteadyResult sr = run_steady(
        st.steady->fine(), st.fp, st.ref, st.c.steady, [&] { return st.steady->cycle(); }, nullptr);
    EXPECT_TRUE(sr.converged);
    return st;
  }();
  return s;
}

std::vector<real> three_steps(WallMethod method) {
  Start& st = start();
  Multigrid mg = *st.steady;
  const AeroelasticSetup ae = make_aeroelastic(st.c);
  structure::TpsOptions tps;
  tps.plane_axes = {0, 2};
  coupling::ModalWall wall(ae.model, st.grid, mg.fine(), ae.scales, ae.start, tps);
  UnsteadyParams up = st.c.time.params;
  up.method = method;
  up.dt = ae.dt();
  UnsteadySolver s(mg, st.grid, st.fp, st.ref, wall, up);
  for (int n = 0; n < 3; ++n) s.step();
  std::vector<real> xi = wall.integrator().state().xi;
  std::printf("xi after 3 steps: %.10e %.10e %.10e %.10e\n", xi[0], xi[1], xi[2], xi[3]);
  return xi;
}

}  // namespace

// Stored from this test (2026-12-15, the grid with the tip closed within the semispan, CFL 5): the
// two methods agree on ξ₁ to 0.11 %. One test for both methods, so the steady start is computed
// once.
TEST(Agard445, ThreeCoupledStepsOfBothMethods) {
  const real tr[4] = {4.6411133433e-05, -4.4942675421e-07, -1.9506906678e-07, 4.0767073723e-08};
  const real mg[4] = {4.6461708234e-05, -5.6577658905e-07, -1.6018825664e-07, 4.5694123202e-08};
  for (auto [method, stored] :
       {std::pair{WallMethod::Transpiration, tr}, std::pair{WallMethod::MovingGrid, mg}}) {
    const std::vector<real> xi = three_steps(method);
    for (int m = 0; m < 4; ++m)
      EXPECT_NEAR(xi[m], stored[m], 1e-4 * std::abs(stored[0]))
          << (method == WallMethod::Transpiration ? "transpiration" : "moving grid") << ", mode "
          << m + 1;
  }
}
