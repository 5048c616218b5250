#include "motion/prescribed.hpp"

#include "motion/surface_motion.hpp"

#include <cmath>

#include "core/error.hpp"

namespace sg {

real PrescribedMotion::pitch(real t) const {
  return pitch_amp * std::sin(omega * t);
}
real PrescribedMotion::pitch_rate(real t) const {
  return pitch_amp * omega * std::cos(omega * t);
}
real PrescribedMotion::plunge(real t) const {
  return plunge_amp * std::sin(omega * t + plunge_phase);
}
real PrescribedMotion::plunge_rate(real t) const {
  return plunge_amp * omega * std::cos(omega * t + plunge_phase);
}

Vec3 mode_shape(const std::string& mode, Vec3 x0, Vec3 pivot) {
  if (mode == "camber") return {0, 4 * x0.x * (1 - x0.x) - 2.0 / 3.0, 0};
  if (mode == "bending") return {0, (x0.x - pivot.x) * (x0.x - pivot.x), 0};
  if (mode == "none") return {};
  input_error("motion.mode = \"{}\": expected \"none\", \"camber\" or \"bending\"", mode);
}

Vec3 PrescribedMotion::displacement(Vec3 x0, real t) const {
  // Nose up is a rotation by −θ about z (the flow runs along +x):
  // d = (R_z(−θ) − I)(x0 − p) + h ŷ + a φ, with cos θ − 1 = −2 sin²(θ/2) for accuracy.
  const real th = pitch(t), s = std::sin(th), cm1 = -2 * std::pow(std::sin(0.5 * th), 2);
  const Vec3 r = x0 - pivot;
  Vec3 d{cm1 * r.x + s * r.y, -s * r.x + cm1 * r.y, 0};
  d.y += plunge(t);
  if (!rigid()) d += (mode_amp * std::sin(omega * t + mode_phase)) * mode_shape(mode, x0, pivot);
  return d;
}

Vec3 PrescribedMotion::velocity(Vec3 x0, real t) const {
  const real th = pitch(t), thd = pitch_rate(t), c = std::cos(th), s = std::sin(th);
  const Vec3 r = x0 - pivot;
  // d/dt of R_z(−θ) r = θ̇ (−s r.x + c r.y, −c r.x − s r.y).
  Vec3 v{thd * (-s * r.x + c * r.y), thd * (-c * r.x - s * r.y), 0};
  v.y += plunge_rate(t);
  if (!rigid())
    v += (mode_amp * omega * std::cos(omega * t + mode_phase)) * mode_shape(mode, x0, pivot);
  return v;
}

SurfaceMotion motion_at(const PrescribedMotion& m, real t) {
  return {[m, t](Vec3 x0) { return m.displacement(x0, t); },
          [m, t](Vec3 x0) { return m.velocity(x0, t); }, m.rigid()};
}

}  // namespace sg
