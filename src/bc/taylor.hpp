// The second-order transpiration wall (docs/theory.md §7b): the first-order Taylor term (d·∇)φ
// that carries the flow state from the mean wall P0 to the displaced wall P = P0 + d, as small
// pointwise pieces. The stencil that feeds them lives in solver/wall_taylor.cpp.
#pragma once
#include <cmath>

#include "flow/gas.hpp"

namespace sg::bc {

// The smaller of two slopes of the same sign, zero for slopes of opposite sign: at a captured
// shock the slope across the jump is replaced by the one on the smooth side (T.9).
inline real minmod(real a, real b) {
  if (a * b <= 0) return 0;
  return std::abs(a) < std::abs(b) ? a : b;
}

// Weights w with d·∇φ = Σ_a w_a Δφ_a for the differences Δφ_a of a field along the three grid
// directions, whose position differences are e_a: ∇φ solves [e_0; e_1; e_2] ∇φ = Δφ, so
// w = [e_0; e_1; e_2]^{-T} d (Cramer's rule). Exact for a linear field φ.
inline Vec3 directional_weights(Vec3 e0, Vec3 e1, Vec3 e2, Vec3 d) {
  const real det = dot(e0, cross(e1, e2));
  return {dot(d, cross(e1, e2)) / det, dot(e0, cross(d, e2)) / det, dot(e0, cross(e1, d)) / det};
}

// The variables the wall carries along d: the velocity, and the mass flux ρq whose divergence
// along the wall gives the velocity's derivative off it (T.12).
struct WallPrimitive {
  Vec3 q{};
  Vec3 m{};
};
inline WallPrimitive wall_primitive(const State& w) {
  return {(1 / w.density()) * w.momentum(), w.momentum()};
}
inline WallPrimitive operator-(const WallPrimitive& a, const WallPrimitive& b) {
  return {a.q - b.q, a.m - b.m};
}

// Limited difference of one grid direction from the forward and backward differences Δ± over the
// distances h±, rescaled to the central distance h: minmod of the slopes Δ±/h± times h, so that a
// linear field on a stretched straight line is differenced exactly.
inline WallPrimitive limited_difference(const WallPrimitive& fwd, real hf, const WallPrimitive& bwd,
                                        real hb, real h) {
  auto lim = [&](real a, real b) { return h * minmod(a / hf, b / hb); };
  auto vec = [&](Vec3 a, Vec3 b) { return Vec3{lim(a.x, b.x), lim(a.y, b.y), lim(a.z, b.z)}; };
  return {vec(fwd.q, bwd.q), vec(fwd.m, bwd.m)};
}

// The ghost's wall velocity for the condition at the displaced wall,
//   (q(P0) + (d·∇)q)·n′ = q_b·n′   ⇒   q(P0)·n′ = q_b·n′ − ((d·∇)q)·n′            (T.10)
inline real displaced_wall_vbn(real vb_n, Vec3 n, Vec3 dq) {
  return vb_n - dot(dq, n);
}

}  // namespace sg::bc
