// Boundary conditions as ghost-state functions (STYLE.md §3): each builds the state of a ghost
// cell from the interior state and the face; the interior flux then does the rest.
#pragma once
#include <cmath>

#include "flow/gas.hpp"

namespace sg::bc {

// Slip wall, symmetry plane and (with a displaced normal n and body normal velocity vb_n) the
// transpiration wall: the ghost momentum is the interior one reflected about the wall so that the
// face-average velocity satisfies q·n = vb_n (paper eq. 11). Density and pressure are copied, so
// the face pressure is the first interior cell's (first-order extrapolation, paper sec. III).
// With vb_n = 0 the subtraction is exact, so the transpiration wall reduces to the slip wall bit
// for bit.
inline State mirror_ghost(const State& wi, Vec3 n, real vb_n) {
  const real rho = wi.density();
  const Vec3 m = wi.momentum();
  const real mn = dot(m, n) - rho * vb_n;
  const Vec3 mg = m - (2 * mn) * n;
  State g;
  g.density() = rho;
  g.momentum(0) = mg.x;
  g.momentum(1) = mg.y;
  g.momentum(2) = mg.z;
  g.energy() = wi.energy() + 0.5 * (dot(mg, mg) - dot(m, m)) / rho;
  return g;
}

// Characteristic far field from the Riemann invariants normal to the boundary, n the outward unit
// normal. Subsonic: R+ = q_n + 2c/(γ−1) leaves the domain, R− = q_n∞ − 2c∞/(γ−1) enters; entropy
// and tangential velocity come from upstream (free stream at inflow, interior at outflow).
// Supersonic: all from upstream. A boundary moving with normal speed vb (along n) takes the
// normal velocities relative to it.
inline State farfield_ghost(const State& wi, Vec3 n, const Primitive& inf, const Gas& g,
                            real vb = 0) {
  const Primitive pi = to_primitive(wi, g);
  const real ci = sound_speed(pi.rho, pi.p, g), cinf = sound_speed(inf.rho, inf.p, g);
  const real qni = dot(pi.q, n) - vb, qninf = dot(inf.q, n) - vb;
  if (qninf <= -cinf) return to_conservative(inf, g);  // supersonic inflow
  if (qni >= ci) return wi;                            // supersonic outflow
  const real gm1 = g.gamma - 1;
  const real rplus = qni + 2 * ci / gm1, rminus = qninf - 2 * cinf / gm1;
  const real qn = 0.5 * (rplus + rminus), c = 0.25 * gm1 * (rplus - rminus);
  const bool inflow = qn < 0;
  const Primitive& up = inflow ? inf : pi;
  const real entropy = up.p / std::pow(up.rho, g.gamma);
  Primitive b;
  b.q = up.q + (qn + vb - dot(up.q, n)) * n;
  b.rho = std::pow(c * c / (g.gamma * entropy), 1 / gm1);
  b.p = b.rho * c * c / g.gamma;
  return to_conservative(b, g);
}

}  // namespace sg::bc
