// Prescribed motion of a wall (DESIGN.md §4, issue 4): rigid pitch and plunge about a pivot, and a
// mode-like deformation, as functions of the material point x0 of the undeformed wall and time.
//   θ(t) = θ₀ sin ωt (nose up positive, so the incidence is α∞ + θ),  h(t) = h₀ sin(ωt + φ_h),
//   x(x0, t) = R_z(−θ)(x0 − p) + p + h ŷ + a(t) φ(x0),  a(t) = a₀ sin(ωt + φ_a).
// Non-dimensional time: chord / c∞; ω = 2 k |q∞| / c for the reduced frequency k = ωc/(2U∞).
#pragma once
#include <string>

#include "core/types.hpp"

namespace sg {

struct PrescribedMotion {
  real omega = 0;          // angular frequency
  real pitch_amp = 0;      // θ₀ in radians
  Vec3 pivot{0.25, 0, 0};  // pitch axis (along z)
  real plunge_amp = 0;     // h₀ in chords
  real plunge_phase = 0;   // φ_h in radians
  std::string mode = "none";  // deformation shape φ: none | camber (y = (x − p_x)² − ...) | bending
  real mode_amp = 0;          // a₀
  real mode_phase = 0;        // φ_a in radians

  real pitch(real t) const;       // θ(t)
  real pitch_rate(real t) const;  // θ̇(t)
  real plunge(real t) const;
  real plunge_rate(real t) const;
  bool rigid() const { return mode == "none" || mode_amp == 0; }
  bool moves() const { return omega != 0 && (pitch_amp != 0 || plunge_amp != 0 || mode_amp != 0); }

  Vec3 displacement(Vec3 x0, real t) const;  // d = x(x0, t) − x0, exactly zero at zero amplitude
  Vec3 position(Vec3 x0, real t) const { return x0 + displacement(x0, t); }
  Vec3 velocity(Vec3 x0, real t) const;  // ∂x/∂t at fixed x0
};

// Mode shapes φ(x0) for the deformation (unit amplitude, chord 1, leading edge at x = 0):
//   camber:  φ = (0, 4 x(1 − x) − ⅔, 0): a parabolic camber change of zero mean;
//   bending: φ = (0, (x − p_x)², 0): a chordwise bending about the pivot.
Vec3 mode_shape(const std::string& mode, Vec3 x0, Vec3 pivot);

}  // namespace sg
