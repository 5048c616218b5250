// Modal BDF2 integrator: free vibration frequency and damping against BDF2's own dispersion,
// forced-response order 2 under Δt halving, sub-iteration semantics, bit-exact save/restore.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "structure/identify.hpp"
#include "structure/modal_integrator.hpp"

namespace {

using namespace sg::structure;
using cplx = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// Discrete pole of constant-step BDF2 for y' = λy: the principal root ρ of
// (3/2 − λΔt) ρ² − 2ρ + ½ = 0, seen as s_h = ln ρ / Δt. For λΔt → 0,
// s_h = λ (1 + (λΔt)²/3 − (λΔt)³/4 + …): frequency error ≈ (ωΔt)²/3, added ζ ≈ (ωΔt)³/4.
cplx bdf2_pole(cplx lambda, double dt) {
  const cplx a = 1.5 - lambda * dt, d = std::sqrt(cplx(4) - 2.0 * a);
  const cplx r1 = (2.0 + d) / (2.0 * a), r2 = (2.0 - d) / (2.0 * a);
  return std::log(std::abs(r1) > std::abs(r2) ? r1 : r2) / dt;
}

TEST(StructureIntegrator, FreeVibrationFrequencyAndDamping) {
  const double f = 9.5992, zeta = 0.02, omega = 2 * kPi * f;
  for (int steps_per_cycle : {50, 100, 200}) {
    const double dt = 1 / (f * steps_per_cycle), theta = omega * dt;
    ModalIntegrator integ({{omega, zeta, 1.0}});
    integ.set_initial(0, {{0.0}, {1.0}});  // ξ(0) = 0, ξ'(0) = 1
    std::vector<double> x;
    for (int n = 0; n < 6 * steps_per_cycle; ++n) {
      integ.begin_step(dt);
      integ.solve({0.0});
      integ.accept();
      if (n >= 40) x.push_back(integ.state().xi[0]);  // the parasitic root (≈ 1/3ⁿ) has died
    }
    const IdentifiedMode id = identify_modes(x, dt, {1, false, 0.4}).at(0);
    // The discrete solution is the BDF2 pole exactly, and it differs from the exact pole by the
    // BDF2 dispersion θ²/3 and dissipation θ³/4 (θ = ωΔt).
    const cplx lam(-zeta * omega, omega * std::sqrt(1 - zeta * zeta));
    const cplx sh = bdf2_pole(lam, dt);
    const double f_h = std::abs(sh) / (2 * kPi), zeta_h = -sh.real() / std::abs(sh);
    std::printf(
        "  %3d steps/cycle: f %.6f Hz (BDF2 pole %.6f, exact %.4f), zeta %.6f (%.6f, %.3f)\n",
        steps_per_cycle, id.freq_hz, f_h, f, id.zeta, zeta_h, zeta);
    EXPECT_NEAR(id.freq_hz, f_h, 1e-7 * f);
    EXPECT_NEAR(id.zeta, zeta_h, 1e-7);
    EXPECT_LT(std::abs(id.freq_hz / f - 1), 0.4 * theta * theta);  // leading term θ²/3
    EXPECT_LT(std::abs(id.zeta - zeta), 0.4 * theta * theta);      // O(θ²) at ζ ≠ 0
  }
}

// The damping a run reports that the step adds (bdf2_numerical_damping) is what the integrator
// does to an undamped mode: measured on the free vibration at the steps per period of the AGARD
// modes at the case's step (11–44) and at 4× that step.
TEST(StructureIntegrator, NumericalDampingOfAnUndampedModeIsWhatTheRunReports) {
  const double f = 48.4, omega = 2 * kPi * f;
  for (double steps_per_cycle : {11.0, 16.0, 44.0, 64.0}) {
    const double dt = 1 / (f * steps_per_cycle);
    ModalIntegrator integ({{omega, 0.0, 1.0}});
    integ.set_initial(0, {{0.0}, {1.0}});
    std::vector<double> x;
    for (int n = 0; n < int(8 * steps_per_cycle) + 40; ++n) {
      integ.begin_step(dt);
      integ.solve({0.0});
      integ.accept();
      if (n >= 40) x.push_back(integ.state().xi[0]);
    }
    const double measured = identify_modes(x, dt, {1, false, 0.4}).at(0).zeta;
    const double reported = bdf2_numerical_damping(omega * dt);
    const double theta = omega * dt;
    std::printf("  %4.0f steps/cycle: zeta %.6f measured, %.6f reported, theta^3/4 = %.6f\n",
                steps_per_cycle, measured, reported, theta * theta * theta / 4);
    EXPECT_NEAR(reported, measured, 1e-6 + 1e-4 * measured);
    EXPECT_GT(reported, 0);
  }
  EXPECT_NEAR(bdf2_numerical_damping(2 * kPi / 44), 7.0e-4, 0.2e-4);
  EXPECT_NEAR(bdf2_numerical_damping(2 * kPi / 11), 0.028, 0.001);
  EXPECT_NEAR(bdf2_numerical_damping(1e-3) / (1e-9 / 4), 1, 1e-3);  // (ωΔt)³/4
}

// ξ'' + 2ζωξ' + ω²ξ = (F/m) sin Ωt, ξ(0) = ξ'(0) = 0: exact ξ and ξ'.
struct Forced {
  double omega = 2 * kPi * 5, zeta = 0.05, Omega = 2 * kPi * 3, F = 2, m = 0.5;
  std::array<double, 2> exact(double t) const {
    const cplx H = (F / m) / cplx(omega * omega - Omega * Omega, 2 * zeta * omega * Omega);
    const cplx e = std::exp(cplx(0, Omega * t));
    const double xp = (H * e).imag(), vp = (cplx(0, Omega) * H * e).imag();
    const double xp0 = H.imag(), vp0 = (cplx(0, Omega) * H).imag();
    const double wd = omega * std::sqrt(1 - zeta * zeta), s = zeta * omega;
    const double A = -xp0, B = (-vp0 + s * A) / wd;
    const double ex = std::exp(-s * t), c = std::cos(wd * t), sn = std::sin(wd * t);
    return {xp + ex * (A * c + B * sn), vp + ex * (-s * (A * c + B * sn) + wd * (-A * sn + B * c))};
  }
};

double forced_error(const Forced& p, int n_steps, double T) {
  const double dt = T / n_steps;
  ModalIntegrator integ({{p.omega, p.zeta, p.m}});
  integ.set_initial(0, {{0.0}, {0.0}});
  double err = 0;
  for (int n = 1; n <= n_steps; ++n) {
    integ.begin_step(dt);
    integ.solve({p.F * std::sin(p.Omega * n * dt)});  // implicit: Q at t^{n+1}
    integ.accept();
    const auto ex = p.exact(n * dt);
    err = std::max(err, std::abs(integ.state().xi[0] - ex[0]) +
                            std::abs(integ.state().xi_dot[0] - ex[1]) / p.omega);
  }
  return err;
}

TEST(StructureIntegrator, ForcedResponseSecondOrder) {
  const Forced p;
  const double T = 1.0;
  double e_prev = 0;
  int n_prev = 0;
  for (int n : {200, 400, 800, 1600}) {
    const double e = forced_error(p, n, T);
    if (n_prev) {
      const double order = std::log2(e_prev / e);
      std::printf("  steps %4d -> %4d: error %.3e -> %.3e, observed order %.3f\n", n_prev, n,
                  e_prev, e, order);
      EXPECT_GE(order, 1.8);
      EXPECT_LE(order, 2.2);
    }
    e_prev = e, n_prev = n;
  }
}

TEST(StructureIntegrator, SubIterationsHaveNoSideEffectAndPredictorIsSecondOrder) {
  ModalIntegrator a({{2 * kPi * 10, 0.01, 1}, {2 * kPi * 38, 0.0, 2}});
  a.set_initial(0, {{0.1, 0.0}, {0.0, 1.0}}, {0.0, 0.5});
  ModalIntegrator b = a;
  const double dt = 1e-3;
  for (int n = 0; n < 30; ++n) {
    const std::vector<double> q = {std::sin(n * 0.1), std::cos(n * 0.2)};
    a.begin_step(dt);
    a.solve({5.0, -3.0});  // sub-iterations with wrong forces first
    a.solve({-1.0, 7.0});
    const ModalState sa = a.solve(q);
    a.accept();
    b.begin_step(dt);
    const ModalState sb = b.solve(q);
    b.accept();
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(sa.xi[k], sb.xi[k]);
      EXPECT_EQ(a.state().xi_dot[k], b.state().xi_dot[k]);
    }
  }
  // Predictor error is O(Δt³) per step for ξ: halving Δt divides it by ≈ 8.
  auto pred_err = [](double dt) {
    ModalIntegrator c({{2 * kPi * 10, 0.01, 1}});
    c.set_initial(0, {{0.0}, {1.0}}, {0.0});
    const double pred = c.begin_step(dt).xi[0];
    const double corr = c.solve({0.0}).xi[0];
    (void)corr;
    const double w = 2 * kPi * 10, wd = w * std::sqrt(1 - 1e-4);
    return std::abs(pred - std::exp(-0.01 * w * dt) * std::sin(wd * dt) / wd);
  };
  EXPECT_NEAR(std::log2(pred_err(1e-3) / pred_err(5e-4)), 3.0, 0.1);
}

TEST(StructureIntegrator, SaveRestoreIsBitExact) {
  auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  ModalIntegrator a({{60.0, 0.02, 1.3}, {240.0, 0.0, 0.4}});
  a.set_initial(0, {{0.0, 0.01}, {1.0, 0.0}});
  auto force = [](int n) {
    return std::vector<double>{std::sin(0.05 * n), 0.3 * std::cos(0.11 * n)};
  };
  double dt = 2e-3;
  for (int n = 0; n < 25; ++n) a.begin_step(dt), a.solve(force(n)), a.accept();
  const ModalHistory saved = a.save();
  std::vector<double> run1;
  for (int n = 25; n < 60; ++n) {
    dt = n < 40 ? 2e-3 : 1.5e-3;  // a step change (variable-step BDF2) after the restart point
    a.begin_step(dt), a.solve(force(n)), a.accept();
    run1.push_back(a.state().xi[0]), run1.push_back(a.state().xi_dot[1]);
  }
  ModalIntegrator b({{60.0, 0.02, 1.3}, {240.0, 0.0, 0.4}});
  b.restore(saved);
  std::vector<double> run2;
  for (int n = 25; n < 60; ++n) {
    dt = n < 40 ? 2e-3 : 1.5e-3;
    b.begin_step(dt), b.solve(force(n)), b.accept();
    run2.push_back(b.state().xi[0]), run2.push_back(b.state().xi_dot[1]);
  }
  ASSERT_EQ(run1.size(), run2.size());
  for (std::size_t i = 0; i < run1.size(); ++i) EXPECT_EQ(bits(run1[i]), bits(run2[i]));
  EXPECT_EQ(bits(a.time()), bits(b.time()));
}

TEST(StructureIntegrator, VariableStepStaysSecondOrder) {
  // Alternating Δt (ratio 1.5) with the variable-step weights: still order 2.
  const Forced p;
  auto run = [&](int n_pairs) {
    const double T = 1.0, h = T / (2.5 * n_pairs);  // pairs of (h, 1.5h)
    ModalIntegrator integ({{p.omega, p.zeta, p.m}});
    integ.set_initial(0, {{0.0}, {0.0}});
    double t = 0;
    for (int n = 0; n < 2 * n_pairs; ++n) {
      const double dt = n % 2 ? 1.5 * h : h;
      t += dt;
      integ.begin_step(dt), integ.solve({p.F * std::sin(p.Omega * t)}), integ.accept();
    }
    return std::abs(integ.state().xi[0] - p.exact(t)[0]);
  };
  const double order = std::log2(run(200) / run(400));
  std::printf("  variable step: observed order %.3f\n", order);
  EXPECT_GE(order, 1.8);
  EXPECT_LE(order, 2.2);
}

}  // namespace
