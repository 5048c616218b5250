// Artificial dissipation of the Jameson family at one face between cells L and R, with LL and RR
// the next cells outward (DESIGN.md §3).
//   d = Λ (ε₂ ΔW − ε₄ Δ³W),  ΔW = W_R − W_L,  Δ³W = W_RR − 3W_R + 3W_L − W_LL,
//   ε₂ = k₂ max(ν_L, ν_R),  ε₄ = max(0, k₄ − ε₂),  ν_i = |p_{i+1} − 2p_i + p_{i−1}| / (p_{i+1} +
//   2p_i + p_{i−1}).
// Scalar (JST): Λ is the face spectral radius with Martinelli's directional scaling.
// Matrix (Swanson & Turkel 1992): Λ replaced by |A| of the face-averaged state, its eigenvalues
// limited from below near stagnation and sonic points. On a moving face the contravariant velocity
// is relative to the face: U = q·S − ω.
#pragma once
#include <algorithm>
#include <cmath>

#include "flow/gas.hpp"

namespace sg {

struct DissipationParams {
  enum class Kind { Scalar, Matrix };
  Kind kind = Kind::Scalar;  // converges fastest with multigrid; matrix is sharper at shocks
  real k2 = 0.5;             // shock-switch coefficient
  real k4 = 1.0 / 32;        // background fourth-difference coefficient
  real sigma = 2.0 / 3;      // directional scaling exponent: φ_d = 1 + Σ_e (λ_e/λ_d)^σ
  real vl = 0.25;            // matrix: floor of |U| as a fraction of the spectral radius
  real vn = 0.25;            // matrix: floor of |U ± c|S|| as a fraction of the spectral radius
  bool first_order = false;  // coarse multigrid levels: ε₂ = k2_coarse ΔW only
  // 4 k4: the largest eigenvalue of the coarse levels' first difference, 4 k2_coarse, equals that
  // of the fine level's fourth difference, 16 k4, so the RK and smoothing margins sized for the
  // fine level hold on every level (0.25, twice that, stalls the default case at shocks).
  real k2_coarse = 0.125;
};

inline real pressure_sensor(real pm, real p0, real pp) {
  return std::abs(pp - 2 * p0 + pm) / (pp + 2 * p0 + pm);
}

// |A| X for the flux Jacobian on S at state (avg), A = ∂(G·S)/∂W:
//   |A|X = λa X + δ₁ [1, q, H] + δ₂ [0, n̂, q·n̂],
//   δ₁ = a₁ Δp/c² + a₂ ρΔV,  δ₂ = a₁ ρΔV + a₂ Δp,  a₁ = ½(λ₊+λ₋) − λa,  a₂ = (λ₊−λ₋)/(2c),
// Δp and ρΔV the pressure and normal-velocity parts of X linearised at avg.
inline State matrix_abs(const State& avg, Vec3 S, const State& X, const Gas& g,
                        const DissipationParams& prm, real omega = 0) {
  // Two square roots (c, |S|) and three divisions (1/ρ, 1/|S|, 1/c) serve every quotient: this
  // runs on every face.
  const real inv_rho = 1 / avg.density();
  const Vec3 q = inv_rho * avg.momentum();
  const real qq = dot(q, q);
  const real p = (g.gamma - 1) * (avg.energy() - 0.5 * avg.density() * qq);
  const real c = std::sqrt(g.gamma * p * inv_rho), area = std::sqrt(dot(S, S));
  const real inv_c = 1 / c, inv_area = 1 / area;
  const Vec3 nh = inv_area * S;
  const real U = dot(q, S) - omega, vn = dot(q, nh);
  const real H = (avg.energy() + p) * inv_rho;
  const real ca = c * area;
  const real rad = std::abs(U) + ca;
  const real la = std::max(std::abs(U), prm.vl * rad);
  const real lp = std::max(std::abs(U + ca), prm.vn * rad);
  const real lm = std::max(std::abs(U - ca), prm.vn * rad);
  const Vec3 xm = X.momentum();
  const real dp = (g.gamma - 1) * (X.energy() - dot(q, xm) + 0.5 * qq * X.density());
  const real rdv = dot(nh, xm) - vn * X.density();
  const real a1 = 0.5 * (lp + lm) - la, a2 = 0.5 * (lp - lm) * inv_c;
  const real d1 = a1 * dp * (inv_c * inv_c) + a2 * rdv, d2 = a1 * rdv + a2 * dp;
  State r;
  r.density() = la * X.density() + d1;
  r.momentum(0) = la * xm.x + d1 * q.x + d2 * nh.x;
  r.momentum(1) = la * xm.y + d1 * q.y + d2 * nh.y;
  r.momentum(2) = la * xm.z + d1 * q.z + d2 * nh.z;
  r.energy() = la * X.energy() + d1 * H + d2 * vn;
  return r;
}

// The undivided difference combination ε₂ΔW − ε₄Δ³W of the second-and-fourth-difference scheme
// (no branch: the residual sweep picks the first-order form by a template parameter).
inline State jst_combination(const State& wll, const State& wl, const State& wr, const State& wrr,
                             real nu_l, real nu_r, const DissipationParams& prm) {
  const real e2 = prm.k2 * std::max(nu_l, nu_r);
  const real e4 = std::max(real(0), prm.k4 - e2);
  State x;
  for (int c = 0; c < NVAR; ++c) {
    // Δ³W grouped as (W_RR − W_LL) − 3(W_R − W_L): exactly zero on a uniform state.
    const real d1 = wr.v[c] - wl.v[c];
    x.v[c] = e2 * d1 - e4 * ((wrr.v[c] - wll.v[c]) - 3 * d1);
  }
  return x;
}

// The undivided difference combination ε₂ΔW − ε₄Δ³W, or k₂ΔW on coarse levels.
inline State jst_difference(const State& wll, const State& wl, const State& wr, const State& wrr,
                            real nu_l, real nu_r, const DissipationParams& prm) {
  if (prm.first_order) return prm.k2_coarse * (wr - wl);
  return jst_combination(wll, wl, wr, wrr, nu_l, nu_r, prm);
}

}  // namespace sg
