// Scattered-data transfer between the structural nodes and the CFD wall faces: a thin-plate spline
// in the planform plane (docs/structure.md §2). The structural nodes of a plate model are coplanar,
// so a 3D radial basis with a linear polynomial would be singular; the spline works in the two
// in-plane coordinates chosen by the user.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <vector>

#include "core/types.hpp"
#include "structure/modal.hpp"

namespace sg::structure {

struct TpsOptions {
  std::array<int, 2> plane_axes = {0, 1};  // the two in-plane coordinates (file frame: x, y)
  double regularisation = 0;  // λ ≥ 0 added to the kernel diagonal (smoothing; 0 = interpolate)
};

// Thin-plate radial function φ(r) = r² ln r (φ(0) = 0), the fundamental solution of the
// biharmonic operator in 2D.
inline double tps_kernel(double r) {
  return r > 0 ? r * r * std::log(r) : 0.0;
}

// Dense transfer matrix H (n_targets × n_sources) of the spline
//   s(x) = Σ_j w_j φ(|x − x_j|) + a₀ + a₁ x + a₂ y,
//   [Φ + λI  P] [w]   [u_s]
//   [Pᵀ      0] [a] = [ 0 ],   P = [1 x_j y_j],
// so that u_t = H u_s for each displacement component. Exact for linear fields for any λ;
// exact at the sources for λ = 0. Coordinates are centred and scaled by the source extent
// (the spline is invariant under this: the r² ln s term is absorbed by Σ w_j = 0, Σ w_j x_j = 0).
// Throws sg::InputError if fewer than 3 sources, all sources are collinear in the plane, or (for
// λ = 0) two sources lie at the same place in it.
Eigen::MatrixXd tps_transfer_matrix(const std::vector<Vec3>& sources,
                                    const std::vector<Vec3>& targets, const TpsOptions& opt = {});

// u_t = H u_s, componentwise (displacements, mode shapes).
std::vector<Vec3> transfer(const Eigen::MatrixXd& H, const std::vector<Vec3>& u_s);
// F_s = Hᵀ F_t, componentwise (nodal forces): the adjoint, so that ⟨H u_s, F_t⟩ = ⟨u_s, F_s⟩
// and the virtual work of the loads is the same on both sides.
std::vector<Vec3> transfer_transpose(const Eigen::MatrixXd& H, const std::vector<Vec3>& F_t);

// The modal model seen at `targets` (e.g. CFD wall face centres): same frequencies, masses and
// damping, shapes φ_i(targets) = H φ_i(nodes). Using these φ_i both for the wall displacement
// d = Σ ξ_i φ_i and for the generalised forces Q_i = Σ_f (p_f − p∞) S_f n_f · φ_i(f) makes the
// transfer conservative (see docs/structure.md §2).
ModalModel interpolate_modes(const ModalModel& model, const std::vector<Vec3>& targets,
                             const TpsOptions& opt = {});

}  // namespace sg::structure
