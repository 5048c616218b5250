// The reduced-order route (structure/rom.hpp) on a model system whose flutter point is computed
// independently: the two-degree-of-freedom typical section (plunge h, pitch α about the elastic
// axis) with Theodorsen's unsteady aerodynamics, C(k) in R. T. Jones' two-lag form. Synthetic
// "CFD" pulse runs (one Gaussian pulse per structural mode, the aerodynamic forces integrated in
// time) go through the whole route: Fourier GAF, rational-function fit with lag roots of its own
// choosing (not Jones'), the state-space coupling and its eigenvalues. The reference flutter point
// is the zero of det(K − ω²M − q∞ Q(iωb/U)) in the physical coordinates (frequency domain,
// Newton on U and ω), which shares no code with the route.
#include "structure/rom.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"

using namespace sg::structure;
using cd = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;

// The section of Hodges & Pierce's flutter example: a = −1/5, x_α = 1/10, r_α² = 6/25,
// ω_h/ω_α = 2/5, μ = m/(πρb²) = 20.
struct Section {
  double b = 0.5, a = -0.2, x_alpha = 0.1, r2 = 0.24, omega_a = 50, sigma = 0.4, mu = 20;
  double rho = 1.225;
  double mass() const { return mu * kPi * rho * b * b; }
  Eigen::Matrix2d M() const {
    Eigen::Matrix2d m;
    m << 1, x_alpha * b, x_alpha * b, r2 * b * b;
    return mass() * m;
  }
  Eigen::Matrix2d K() const {
    Eigen::Matrix2d k;
    k << sigma * sigma * omega_a * omega_a, 0, 0, r2 * b * b * omega_a * omega_a;
    return mass() * k;
  }
  // Q(p)/q∞ = P0 + P1 p + P2 p² + C(p)(R0 + R1 p), p = s b/U, coordinates (h down, α nose up),
  // forces (−L, M_ea).
  Eigen::Matrix2d P1() const {
    Eigen::Matrix2d m;
    m << 0, -2 * kPi * b, 0, -2 * kPi * b * b * (0.5 - a);
    return m;
  }
  Eigen::Matrix2d P2() const {
    Eigen::Matrix2d m;
    m << -2 * kPi, 2 * kPi * b * a, 2 * kPi * b * a, -2 * kPi * b * b * (0.125 + a * a);
    return m;
  }
  Eigen::Matrix2d R0() const {
    Eigen::Matrix2d m;
    m << 0, -4 * kPi * b, 0, 4 * kPi * b * b * (a + 0.5);
    return m;
  }
  Eigen::Matrix2d R1() const {
    Eigen::Matrix2d m;
    m << -4 * kPi, -4 * kPi * b * (0.5 - a), 4 * kPi * b * (a + 0.5),
        4 * kPi * b * b * (a + 0.5) * (0.5 - a);
    return m;
  }
  static cd jones(cd p) { return 1.0 - 0.165 * p / (p + 0.0455) - 0.335 * p / (p + 0.3); }
  Eigen::Matrix2cd Q(cd p) const {
    return p * P1().cast<cd>() + p * p * P2().cast<cd>() +
           jones(p) * (R0().cast<cd>() + p * R1().cast<cd>());
  }
};

// Mass-normalised structural modes of the section: ΦᵀMΦ = I, ΦᵀKΦ = diag(ω²).
struct Modes {
  Eigen::Matrix2d phi;
  Eigen::Vector2d omega;
};
Modes modes_of(const Section& s) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(s.K(), s.M());
  return {es.eigenvectors(), es.eigenvalues().cwiseSqrt()};
}

// The synthetic pulse run of mode j at speed U: physical motion x(t) = Φ_j ξ(t), forces from
// Q(p) in the time domain (the Jones lags as states z_l' = x' − β_l (U/b) z_l, RK4 in substeps),
// generalised on the modes, Q_modal = Φᵀ Q.
PulseRun synthetic_run(const Section& s, const Modes& md, int j, double u, double dt, int n,
                       const GaussianPulse& pulse) {
  const double q = 0.5 * s.rho * u * u, tb = s.b / u;
  const double w[2] = {0.165, 0.335}, beta[2] = {0.0455, 0.3};
  // Q(p) = P1 p + P2 p² + C(p)(R0 + R1 p) = A0 + A1 p + A2 p² + Σ w_l(β_l R1 − R0) p/(p + β_l).
  const Eigen::Matrix2d A0 = s.R0(), A1 = s.P1() + (1 - w[0] - w[1]) * s.R1(), A2 = s.P2();
  Eigen::Matrix2d Al[2];
  for (int l = 0; l < 2; ++l) Al[l] = w[l] * (beta[l] * s.R1() - s.R0());
  const Eigen::Vector2d shape = md.phi.col(j);
  auto xi = [&](double t) { return pulse.at(t, 2).xi[j]; };
  auto xi_dot = [&](double t) { return pulse.at(t, 2).xi_dot[j]; };
  auto xi_ddot = [&](double t) {
    const double x = (t - pulse.t0) / pulse.sigma;
    return xi(t) * (x * x - 1) / (pulse.sigma * pulse.sigma);
  };
  PulseRun r;
  r.mode = j;
  r.dt = dt;
  r.q.assign(2, {});
  double z[2] = {0, 0};  // lag states per unit shape (the motion is along one shape)
  double t = 0;
  const int sub = 20;
  for (int k = 1; k <= n; ++k) {
    for (int i = 0; i < sub; ++i) {
      const double h = dt / sub;
      for (int l = 0; l < 2; ++l) {
        auto f = [&](double tt, double zz) { return xi_dot(tt) - beta[l] / tb * zz; };
        const double k1 = f(t, z[l]), k2 = f(t + h / 2, z[l] + h / 2 * k1),
                     k3 = f(t + h / 2, z[l] + h / 2 * k2), k4 = f(t + h, z[l] + h * k3);
        z[l] += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      t += h;
    }
    const Eigen::Vector2d f =
        q * (A0 * shape * xi(t) + A1 * shape * tb * xi_dot(t) + A2 * shape * tb * tb * xi_ddot(t) +
             Al[0] * shape * z[0] + Al[1] * shape * z[1]);
    const Eigen::Vector2d fm = md.phi.transpose() * f;
    r.xi.push_back(xi(t));
    for (int i = 0; i < 2; ++i) r.q[i].push_back(fm(i));
  }
  return r;
}

// The reference: (U, ω) with det(K − ω²M − q∞ Q(iωb/U)) = 0, by Newton from a scan of the
// smallest |det| on a grid.
std::pair<double, double> determinant_flutter(const Section& s) {
  auto det = [&](double u, double w) {
    const Eigen::Matrix2cd D =
        s.K().cast<cd>() - w * w * s.M().cast<cd>() - 0.5 * s.rho * u * u * s.Q(cd(0, w * s.b / u));
    return D.determinant();
  };
  // Scan: for each U the ω where Im det changes sign, and Re det there.
  double best_u = 0, best_w = 0, best = 1e300;
  for (double u = 10; u <= 200; u += 1)
    for (double w = 5; w <= 80; w += 0.25) {
      const double v = std::abs(det(u, w)) / std::pow(s.mass() * s.omega_a * s.omega_a, 2);
      if (v < best) {
        best = v;
        best_u = u;
        best_w = w;
      }
    }
  double u = best_u, w = best_w;
  for (int it = 0; it < 50; ++it) {
    const cd g = det(u, w);
    const double hu = 1e-6 * u, hw = 1e-6 * w;
    const cd gu = (det(u + hu, w) - g) / hu, gw = (det(u, w + hw) - g) / hw;
    Eigen::Matrix2d J;
    J << gu.real(), gw.real(), gu.imag(), gw.imag();
    const Eigen::Vector2d d = J.partialPivLu().solve(Eigen::Vector2d(-g.real(), -g.imag()));
    u += d(0);
    w += d(1);
    if (std::abs(d(0)) < 1e-12 * u && std::abs(d(1)) < 1e-12 * w) break;
  }
  return {u, w};
}

struct Route {
  AeroelasticRom rom;
  RomFlutter flutter;
};

Route route(const Section& s, double u_ref, int n_lags) {
  const Modes md = modes_of(s);
  const double dt = 2 * kPi / s.omega_a / 40;
  GaussianPulse pulse;
  pulse.sigma = 3 * dt;
  pulse.t0 = 6 * pulse.sigma;
  pulse.amplitude = 1e-3;
  std::vector<PulseRun> runs;
  for (int j = 0; j < 2; ++j) {
    pulse.mode = j;
    runs.push_back(synthetic_run(s, md, j, u_ref, dt, 800, pulse));
  }
  Route r;
  r.rom.b = s.b;
  r.rom.rho = s.rho;
  for (int j = 0; j < 2; ++j) r.rom.modes.push_back({md.omega(j), 0.0, 1.0});
  // The reduced frequencies of the modes down to 20 m/s, twice over.
  const double k_max = 2 * md.omega(1) * s.b / 20;
  r.rom.rfa =
      fit_rfa(gaf_from_pulses(runs, s.b, u_ref, 0.5 * s.rho * u_ref * u_ref, k_max), {}, n_lags);
  r.flutter = rom_flutter(r.rom, 5, 200, 200);
  return r;
}

}  // namespace

TEST(ReducedOrder, TypicalSectionFlutterPointMatchesTheDeterminantSolution) {
  const Section s;
  const auto [u_ref, w_ref] = determinant_flutter(s);
  std::printf("determinant: U_f = %.4f m/s (U/(b w_a) = %.4f), w_f/w_a = %.4f\n", u_ref,
              u_ref / (s.b * s.omega_a), w_ref / s.omega_a);
  ASSERT_GT(u_ref, 20);
  ASSERT_LT(u_ref, 150);
  // The pulses at a speed far from flutter: the GAF per unit q∞ depend on k alone.
  for (double u_pulse : {0.6 * u_ref, 1.3 * u_ref}) {
    const Route r = route(s, u_pulse, 4);
    std::printf("pulses at U = %.1f: rfa rms error %.2e; ", u_pulse, r.rom.rfa.rms_error);
    ASSERT_TRUE(r.flutter.speed) << r.flutter.note;
    std::printf("ROM U_f = %.4f, w_f/w_a = %.4f (branch %d)\n", *r.flutter.speed,
                *r.flutter.omega / s.omega_a, r.flutter.branch);
    EXPECT_NEAR(*r.flutter.speed / u_ref, 1.0, 0.005) << u_pulse;
    EXPECT_NEAR(*r.flutter.omega / w_ref, 1.0, 0.005) << u_pulse;
    EXPECT_LT(r.rom.rfa.rms_error, 1e-2);
  }
}

TEST(ReducedOrder, RootLocusStartsAtTheModesWithTheirAddedMassAndIsStableBelowFlutter) {
  const Section s;
  const Route r = route(s, 40, 4);
  const Modes md = modes_of(s);
  // As U → 0 the forces leave only the apparent mass, q∞ (b/U)² A2 = ½ρb² A2: the structural
  // modes with the section's added mass (Theodorsen's noncirculatory terms, P2).
  const Eigen::Matrix2d m_eff =
      Eigen::Matrix2d::Identity() - 0.5 * s.rho * s.b * s.b * md.phi.transpose() * s.P2() * md.phi;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(
      Eigen::Matrix2d(md.omega.cwiseAbs2().asDiagonal()), m_eff);
  const auto low = r.rom.roots(0.01);
  ASSERT_EQ(low.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(low[j].omega / std::sqrt(es.eigenvalues()(j)), 1.0, 2e-3) << j;
    EXPECT_GT(std::abs(low[j].omega / md.omega(j) - 1), 0.01) << "no added mass seen";
  }
  for (double u : {10.0, 30.0, 50.0})
    for (const auto& root : r.rom.roots(u)) EXPECT_GT(root.zeta, 0) << u << " " << root.omega;
  bool unstable = false;
  for (const auto& root : r.rom.roots(60.0)) unstable |= root.zeta < 0;
  EXPECT_TRUE(unstable);
}

TEST(ReducedOrder, PulseRunsMustBeOnePerModeOfEqualLength) {
  PulseRun a;
  a.mode = 0;
  a.dt = 0.01;
  a.xi.assign(20, 0.0);
  a.xi[3] = 1;
  a.q.assign(2, std::vector<double>(20, 0.0));
  PulseRun b = a;
  EXPECT_THROW(gaf_from_pulses({a, b}, 1, 1, 1), sg::InputError);  // mode 1 twice
  b.mode = 1;
  b.q[1].resize(10);
  EXPECT_THROW(gaf_from_pulses({a, b}, 1, 1, 1), sg::InputError);
}

// With dt > 0 the model's roots are those of the modal equations as the time-domain runs
// integrate them: here without aerodynamics (all GAF matrices zero), against the step map of the
// integrator itself (bdf_mode_step on (ξⁿ, vⁿ, ξⁿ⁻¹, vⁿ⁻¹)), whose eigenvalues z give
// s = ln z / Δt. Broken by hand: dt = 0 in the model (the continuous roots) fails by ζ ≈ 5e-3.
TEST(ReducedOrder, Bdf2StructureHasTheRootsOfTheModalIntegrator) {
  AeroelasticRom rom;
  rom.modes = {{50.0, 0.02, 1.0}, {120.0, 0.0, 2.0}};
  rom.rfa.beta = {0.1};
  rom.rfa.a.assign(4, Eigen::MatrixXd::Zero(2, 2));
  const double dt = 2 * kPi / 50 / 20;
  rom.dt = dt;
  const auto roots = rom.roots(100.0);
  ASSERT_EQ(roots.size(), 2u);
  const Bdf2Weights w = bdf2_weights(dt, dt);
  for (int m = 0; m < 2; ++m) {
    Eigen::Matrix4d step;
    for (int c = 0; c < 4; ++c) {
      double e[4] = {0, 0, 0, 0};
      e[c] = 1;
      const ModeValue next = bdf_mode_step(rom.modes[m], w, dt, {e[0], e[1]}, {e[2], e[3]}, 0.0);
      step.col(c) << next.xi, next.xi_dot, e[0], e[1];
    }
    const Eigen::Vector4cd z = step.eigenvalues();
    std::complex<double> best = 0;
    for (int i = 0; i < 4; ++i)
      if (z(i).imag() > 0 && std::abs(z(i)) > std::abs(best)) best = z(i);
    const std::complex<double> s = std::log(best) / dt;
    const double zeta = -s.real() / std::abs(s);
    EXPECT_NEAR(roots[m].omega / std::abs(s), 1.0, 1e-9) << m;
    EXPECT_NEAR(roots[m].zeta, zeta, 1e-9) << m;
    // BDF2 damps: the discrete root is more damped than the mode itself.
    EXPECT_GT(roots[m].zeta, rom.modes[m].zeta + 1e-3) << m;
  }
}
