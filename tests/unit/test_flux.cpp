// Properties of the pointwise physics on skewed normals (STYLE.md §11): consistency, rotation
// invariance, no dissipation on a uniform state, the matrix |A| against its definition.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <random>

#include "bc/ghost.hpp"
#include "numerics/dissipation.hpp"

using namespace sg;

namespace {

const Gas gas;

State sample_state(std::mt19937& g) {
  std::uniform_real_distribution<real> u(-1, 1);
  Primitive p;
  p.rho = 1 + 0.3 * u(g);
  p.q = {0.8 * u(g), 0.8 * u(g), 0.8 * u(g)};
  p.p = 0.7 + 0.2 * u(g);
  return to_conservative(p, gas);
}

Vec3 sample_normal(std::mt19937& g) {
  std::uniform_real_distribution<real> u(-1, 1);
  return {u(g), u(g), u(g)};
}

// Rotation matrix from three angles.
struct Rot {
  real m[3][3];
  Vec3 operator()(Vec3 v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  State operator()(const State& w) const {
    const Vec3 m2 = (*this)(w.momentum());
    State r = w;
    r.momentum(0) = m2.x;
    r.momentum(1) = m2.y;
    r.momentum(2) = m2.z;
    return r;
  }
};

Rot rotation(real a, real b, real c) {
  const real ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b),
             cc = std::cos(c), sc = std::sin(c);
  // Rz(a) Ry(b) Rx(c)
  return {{{ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc},
           {sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc},
           {-sb, cb * sc, cb * cc}}};
}

}  // namespace

TEST(Flux, EqualsPhysicalFluxFromPrimitives) {
  // G·S from the primitive variables, written out component by component: ρ q·S, ρu q·S + p S_x,
  // …, ρH q·S with H = γp/((γ−1)ρ) + |q|²/2; and linear in S.
  std::mt19937 g(1);
  for (int n = 0; n < 100; ++n) {
    const State w = sample_state(g);
    const Vec3 S = sample_normal(g), S2 = sample_normal(g);
    const Primitive pr = to_primitive(w, gas);
    const real qs = dot(pr.q, S);
    const real H = gas.gamma * pr.p / ((gas.gamma - 1) * pr.rho) + 0.5 * dot(pr.q, pr.q);
    const State e = flux(w, pressure(w, gas), S);
    EXPECT_NEAR(e.density(), pr.rho * qs, 1e-14);
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(e.momentum(d), pr.rho * pr.q[d] * qs + pr.p * S[d], 1e-14);
    EXPECT_NEAR(e.energy(), pr.rho * H * qs, 1e-13);
    const State sum = flux(w, pressure(w, gas), S + S2);
    const State parts = e + flux(w, pressure(w, gas), S2);
    for (int c = 0; c < NVAR; ++c) EXPECT_NEAR(sum[c], parts[c], 1e-14) << "component " << c;
  }
}

TEST(Flux, RotationInvariance) {
  std::mt19937 g(2);
  for (int n = 0; n < 100; ++n) {
    const State w = sample_state(g);
    const Vec3 S = sample_normal(g);
    const Rot R = rotation(0.3 * n, 0.7 + 0.1 * n, -0.2 * n);
    const State f = flux(w, pressure(w, gas), S);
    const State fr = flux(R(w), pressure(R(w), gas), R(S));
    const State rf = R(f);
    for (int c = 0; c < NVAR; ++c) EXPECT_NEAR(fr[c], rf[c], 1e-13) << "component " << c;
    // Matrix dissipation of a random difference rotates too.
    const State x = sample_state(g) - sample_state(g);
    DissipationParams prm;
    const State d = matrix_abs(w, S, x, gas, prm);
    const State dr = matrix_abs(R(w), R(S), R(x), gas, prm);
    const State rd = R(d);
    for (int c = 0; c < NVAR; ++c) EXPECT_NEAR(dr[c], rd[c], 1e-12) << "component " << c;
  }
}

TEST(Dissipation, ZeroOnUniformState) {
  std::mt19937 g(3);
  DissipationParams prm;
  for (int n = 0; n < 50; ++n) {
    const State w = sample_state(g);
    const real p = pressure(w, gas);
    const real nu = pressure_sensor(p, p, p);
    EXPECT_EQ(nu, 0.0);
    const State x = jst_difference(w, w, w, w, nu, nu, prm);
    for (int c = 0; c < NVAR; ++c) EXPECT_EQ(x[c], 0.0);
    const State d = matrix_abs(w, sample_normal(g), x, gas, prm);
    for (int c = 0; c < NVAR; ++c) EXPECT_EQ(d[c], 0.0);
  }
}

TEST(Dissipation, MatrixEqualsJacobianWhenSupersonic) {
  // For a supersonic state along S (all eigenvalues positive) and no limiting, |A| X = A X, with
  // A X the flux derivative by finite differences.
  std::mt19937 g(4);
  DissipationParams prm;
  prm.vl = prm.vn = 0;
  for (int n = 0; n < 20; ++n) {
    Primitive p;
    p.rho = 1.1;
    p.p = 0.6;
    const Vec3 S = sample_normal(g);
    const real c = sound_speed(p.rho, p.p, gas);
    p.q = (2.5 * c / norm(S)) * S + Vec3{0.01, -0.02, 0.03};
    const State w = to_conservative(p, gas);
    const State x = 1e-6 * (sample_state(g) - sample_state(g));
    const State ax = flux(w + x, pressure(w + x, gas), S) - flux(w, pressure(w, gas), S);
    const State d = matrix_abs(w, S, x, gas, prm);
    for (int k = 0; k < NVAR; ++k) EXPECT_NEAR(d[k], ax[k], 1e-10) << k;
  }
}

namespace {

// The eigensystem of A = ∂(G·S)/∂W in conservative variables, written out: the entropy wave
// [1, q, |q|²/2] and two shear waves [0, t, q·t] (t ⊥ n̂) with eigenvalue U = q·S, and the
// acoustic waves [1, q ± c n̂, H ± c q·n̂] with U ± c|S|.
struct Eigensystem {
  std::array<State, 5> r;
  std::array<real, 5> lambda;
};

State column(real a, Vec3 m, real e) {
  State s;
  s.density() = a;
  for (int d = 0; d < 3; ++d) s.momentum(d) = m[d];
  s.energy() = e;
  return s;
}

Eigensystem eigensystem(const Primitive& p, Vec3 S) {
  const real area = norm(S), c = sound_speed(p.rho, p.p, gas);
  const Vec3 nh = (1 / area) * S;
  // Two unit tangents: Gram–Schmidt on the axis least aligned with n̂.
  Vec3 a{1, 0, 0};
  if (std::abs(nh.y) < std::abs(nh[0]) && std::abs(nh.y) <= std::abs(nh.z))
    a = {0, 1, 0};
  else if (std::abs(nh.z) < std::abs(nh[0]))
    a = {0, 0, 1};
  Vec3 t1 = a - dot(a, nh) * nh;
  t1 = (1 / norm(t1)) * t1;
  const Vec3 t2 = cross(nh, t1);
  const real U = dot(p.q, S), vn = dot(p.q, nh), qq = dot(p.q, p.q);
  const real H = gas.gamma * p.p / ((gas.gamma - 1) * p.rho) + 0.5 * qq;
  Eigensystem es;
  es.r = {column(1, p.q, 0.5 * qq), column(0, t1, dot(p.q, t1)), column(0, t2, dot(p.q, t2)),
          column(1, p.q + c * nh, H + c * vn), column(1, p.q - c * nh, H - c * vn)};
  es.lambda = {U, U, U, U + c * area, U - c * area};
  return es;
}

// A r by central differences of the flux (step 1e-6).
State jacobian_times(const State& w, Vec3 S, const State& r) {
  const real h = 1e-6;
  const State a = w + h * r, b = w - h * r;
  return (0.5 / h) * (flux(a, pressure(a, gas), S) - flux(b, pressure(b, gas), S));
}

// R |Λ| R⁻¹ X with the limited eigenvalues of dissipation.hpp: max(|U|, vl ρ_S) for the
// entropy and shear waves, max(|U ± c|S||, vn ρ_S) for the acoustic ones, ρ_S = |U| + c|S|.
State eigen_abs(const Primitive& p, Vec3 S, const State& x, const DissipationParams& prm) {
  const Eigensystem es = eigensystem(p, S);
  Eigen::Matrix<real, 5, 5> R;
  Eigen::Matrix<real, 5, 1> X;
  for (int k = 0; k < 5; ++k) {
    X(k) = x[k];
    for (int m = 0; m < 5; ++m) R(m, k) = es.r[k][m];
  }
  const Eigen::Matrix<real, 5, 1> alpha = R.fullPivLu().solve(X);
  const real rad = std::abs(es.lambda[0]) + (es.lambda[3] - es.lambda[0]);
  State out;
  for (int k = 0; k < 5; ++k) {
    const real floor = (k < 3 ? prm.vl : prm.vn) * rad;
    out = out + (std::max(std::abs(es.lambda[k]), floor) * alpha(k)) * es.r[k];
  }
  return out;
}

// Subsonic states with normal Mach number `mn` along S, in several directions of S.
Primitive subsonic_state(std::mt19937& g, Vec3 S, real mn) {
  std::uniform_real_distribution<real> u(-1, 1);
  Primitive p;
  p.rho = 1 + 0.3 * u(g);
  p.p = 0.7 + 0.2 * u(g);
  const Vec3 nh = (1 / norm(S)) * S;
  const Vec3 tangential = Vec3{0.4 * u(g), 0.4 * u(g), 0.4 * u(g)};
  p.q = tangential - dot(tangential, nh) * nh + (mn * sound_speed(p.rho, p.p, gas)) * nh;
  return p;
}

std::vector<Vec3> directions(std::mt19937& g) {
  std::vector<Vec3> s = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-0.3, 0.02, 0}, {0.6, -0.8, 0.5}};
  for (int n = 0; n < 5; ++n) s.push_back(sample_normal(g));
  return s;
}

}  // namespace

TEST(Dissipation, EigenvectorsOfTheFluxJacobian) {
  // The acoustic, shear and entropy vectors above are eigenvectors of the flux Jacobian (by finite
  // differences, independent of matrix_abs), and matrix_abs without limiting scales each by |λ|.
  std::mt19937 g(6);
  DissipationParams prm;
  prm.vl = prm.vn = 0;
  for (const Vec3 S : directions(g))
    for (const real mn : {-0.7, -0.2, 0.05, 0.4, 0.85}) {
      const Primitive p = subsonic_state(g, S, mn);
      const State w = to_conservative(p, gas);
      const Eigensystem es = eigensystem(p, S);
      const char* wave[5] = {"entropy", "shear 1", "shear 2", "acoustic +", "acoustic -"};
      for (int k = 0; k < 5; ++k) {
        const State ar = jacobian_times(w, S, es.r[k]);
        const State d = matrix_abs(w, S, es.r[k], gas, prm);
        for (int m = 0; m < NVAR; ++m) {
          EXPECT_NEAR(ar[m], es.lambda[k] * es.r[k][m], 1e-8) << wave[k] << " component " << m;
          EXPECT_NEAR(d[m], std::abs(es.lambda[k]) * es.r[k][m], 1e-12)
              << wave[k] << " component " << m;
        }
      }
    }
}

TEST(Dissipation, MatrixEqualsEigenDecompositionSubsonic) {
  // |A| X = R |Λ| R⁻¹ X for subsonic states in several directions, both signs of U, with and
  // without the eigenvalue limiting (near stagnation, mn = 0.05, and near sonic, mn = 0.85, the
  // default floors act).
  std::mt19937 g(4);
  DissipationParams limited, exact;
  exact.vl = exact.vn = 0;
  for (const Vec3 S : directions(g))
    for (const real mn : {-0.7, -0.2, 0.05, 0.4, 0.85})
      for (const DissipationParams& prm : {exact, limited}) {
        const Primitive p = subsonic_state(g, S, mn);
        const State w = to_conservative(p, gas);
        const State x = sample_state(g) - sample_state(g);
        const State d = matrix_abs(w, S, x, gas, prm);
        const State e = eigen_abs(p, S, x, prm);
        for (int k = 0; k < NVAR; ++k)
          EXPECT_NEAR(d[k], e[k], 1e-12 * (1 + std::abs(e[k])))
              << "component " << k << ", mn " << mn << ", vl " << prm.vl;
      }
}

TEST(Dissipation, MatrixIsPositive) {
  // X · |A| X ≥ 0 is not invariant in conservative variables, but |A| has nonnegative
  // eigenvalues: check that |A| applied to A's eigenvector of U gives |U| times it.
  Primitive p;
  p.rho = 1;
  p.p = 1 / 1.4;
  p.q = {0.5, 0.1, 0};
  const State w = to_conservative(p, gas);
  const Vec3 S{1, 0, 0};
  DissipationParams prm;
  prm.vl = prm.vn = 0;
  // Entropy wave: Δρ = 1, Δq = 0, Δp = 0.
  State x;
  x.density() = 1;
  x.momentum(0) = p.q.x;
  x.momentum(1) = p.q.y;
  x.momentum(2) = p.q.z;
  x.energy() = 0.5 * dot(p.q, p.q);
  const State d = matrix_abs(w, S, x, gas, prm);
  for (int k = 0; k < NVAR; ++k) EXPECT_NEAR(d[k], 0.5 * x[k], 1e-14);
}

TEST(WallGhost, FaceVelocityIsBodyVelocity) {
  std::mt19937 g(5);
  for (int n = 0; n < 50; ++n) {
    const State w = sample_state(g);
    Vec3 nn = sample_normal(g);
    nn = (1 / norm(nn)) * nn;
    const real vb = 0.1 * (n % 5);
    const State gst = bc::mirror_ghost(w, nn, vb);
    const Vec3 qf = (0.5 / w.density()) * (w.momentum() + gst.momentum());
    EXPECT_NEAR(dot(qf, nn), vb, 1e-14);
    EXPECT_NEAR(pressure(gst, gas), pressure(w, gas), 1e-13);
    EXPECT_EQ(gst.density(), w.density());
  }
}

TEST(FarfieldGhost, FreeStreamIsFixedPoint) {
  Primitive inf;
  inf.rho = 1;
  inf.p = 1 / 1.4;
  inf.q = {0.8, 0.05, 0};
  const State w = to_conservative(inf, gas);
  for (Vec3 n : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0.6, -0.8, 0}}) {
    const State gst = bc::farfield_ghost(w, n, inf, gas);
    for (int k = 0; k < NVAR; ++k) EXPECT_NEAR(gst[k], w[k], 1e-14);
  }
}
