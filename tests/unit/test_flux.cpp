// Properties of the pointwise physics on skewed normals (STYLE.md §11): consistency, rotation
// invariance, no dissipation on a uniform state, the matrix |A| against its definition.
#include <gtest/gtest.h>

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

TEST(Flux, ConsistentWithPhysicalFlux) {
  std::mt19937 g(1);
  for (int n = 0; n < 100; ++n) {
    const State w = sample_state(g);
    const Vec3 S = sample_normal(g);
    const real p = pressure(w, gas);
    const State f = 0.5 * (flux(w, p, S) + flux(w, p, S));
    const State e = flux(w, p, S);
    for (int c = 0; c < NVAR; ++c) EXPECT_NEAR(f[c], e[c], 1e-15);
    // Mass flux is ρ q·S, energy flux ρH q·S.
    const Primitive pr = to_primitive(w, gas);
    EXPECT_NEAR(e.density(), pr.rho * dot(pr.q, S), 1e-14);
    EXPECT_NEAR(e.energy(), (w.energy() + p) * dot(pr.q, S), 1e-14);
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

TEST(Dissipation, MatrixEqualsEigenDecomposition) {
  // Without eigenvalue limiting, |A| X must equal R |Λ| R⁻¹ X; check instead that for a
  // supersonic state along S (all eigenvalues positive) |A| X = A X, with A X the flux
  // derivative by finite differences.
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
