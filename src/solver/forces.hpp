// Integrated loads on the wall patches: pressure force F = −Σ (p − p∞) S_f (S_f the wall face
// area vector pointing into the fluid, p the first interior cell's, consistent with the wall BC),
// moment M = Σ (x_f − x_ref) × dF, and coefficients on the reference values.
#pragma once
#include <vector>

#include "solver/operator.hpp"

namespace sg {

struct ReferenceValues {
  real area = 1;    // reference area (2D slab: chord × span)
  real length = 1;  // reference chord for moments
  Vec3 moment_point{0.25, 0, 0};
};

struct Forces {
  Vec3 force{}, moment{};
  real CL = 0, CD = 0, CY = 0, CM = 0;  // CM: pitching moment, nose up positive
};

Forces integrate_forces(const Level& lv, const FlowParams& fp, const ReferenceValues& ref);

// Generalised forces Q_i = −Σ_f (p − p∞) S_f·φ_i(f) (S_f as in integrate_forces, so Q_i is the
// virtual work of the pressure force on the wall for the displacement field φ_i) for surface
// vector fields given per wall face, φ[i][f], f in the order of wall_surface.
std::vector<real> generalised_forces(const Level& lv, const FlowParams& fp,
                                     const std::vector<std::vector<Vec3>>& phi);

// Per wall face, in the order of wall_surface: the pressure force −(p − p∞) S_f (as the loads sum
// it) and the face area |S_f|.
struct WallFaceLoad {
  Vec3 force;
  real area = 0;
};
std::vector<WallFaceLoad> wall_face_loads(const Level& lv, const FlowParams& fp);

struct SurfacePoint {
  Vec3 x;       // face centre
  Vec3 normal;  // unit normal into the fluid
  real cp = 0;
  std::string patch;
  real entropy = 0;  // entropy_error of the first interior cell (not in checkpoints)
};
std::vector<SurfacePoint> wall_surface(const Level& lv, const FlowParams& fp);
// The centres of the wall faces alone, in the same order (no flow state needed).
std::vector<Vec3> wall_face_centres(const Level& lv);

// Cp = (p − p∞)/(½ ρ∞ |q∞|²).
inline real pressure_coefficient(real p, const Primitive& inf) {
  return (p - inf.p) / (0.5 * inf.rho * dot(inf.q, inf.q));
}

// (p/p∞)(ρ∞/ρ)^γ − 1: zero in isentropic flow from the free stream, so at a wall ahead of any
// shock it is the entropy the scheme's dissipation has made (Euler grid studies use it as the
// error measure of a smooth solution).
inline real entropy_error(real p, real rho, const FlowParams& fp) {
  return p / fp.inf.p * std::pow(fp.inf.rho / rho, fp.gas.gamma) - 1;
}

}  // namespace sg
