// The modal structure as the moving wall of the flow (DESIGN.md §4, docs/theory.md §8): mode
// shapes interpolated once to the CFD wall (nodes for the displacement, face centres for the
// loads, the same thin-plate spline for both, so the transfer conserves virtual work), the modal
// equations ξ_i'' + 2ζ_i ω_i ξ_i' + ω_i² ξ_i = Q_i/m_i integrated by BDF2 inside the dual-time
// sub-iterations of the flow, and the wall d = Σ ξ_i φ_i, q_b = Σ ξ_i' φ_i handed to either wall
// method. The structure works in SI units, the flow in its own (ρ∞, a∞, the grid's length unit).
#pragma once
#include <functional>

#include "coupling/wall_mesh.hpp"
#include "structure/interpolation.hpp"
#include "structure/modal_integrator.hpp"
#include "unsteady/unsteady.hpp"

namespace sg::coupling {

// SI values of the flow's units: ρ = ρ∞, velocity a∞, length `length` metres per grid unit, so
// pressure ρ∞a∞², time length/a∞.
struct FlowScales {
  double length = 1;  // [m] per grid unit
  double rho = 1;     // ρ∞ [kg/m³]
  double a = 1;       // a∞ [m/s]
  double time() const { return length / a; }
  double pressure() const { return rho * a * a; }
};

class ModalWall final : public CoupledStructure {
 public:
  // `model` in the solver frame and SI units (nodes in metres); `base` the undeformed grid and
  // `fine` its level (for the order of the wall faces); `start` the modal state at t = 0.
  ModalWall(const structure::ModalModel& model, const Grid& base, const Level& fine,
            const FlowScales& scales, const structure::ModalState& start,
            const structure::TpsOptions& tps);

  void begin_step(real t, real dt) override;
  SurfaceMotion motion() const override;
  real update(const Level& fine, const FlowParams& fp) override;
  void end_step() override;
  std::vector<real> record() const override;
  std::vector<std::string> record_names() const override { return record_names(n_modes()); }
  // The names of record(): xi1…, xi_dot1…, Q1… for n modes.
  static std::vector<std::string> record_names(int n);
  std::vector<real> save() const override;
  void restore(const std::vector<real>& state) override;

  // Forced motion (the pulse runs of the reduced-order model): the modal state follows
  // `state_at(t)` (t in seconds) instead of the modal equations; the loads are still computed
  // and recorded.
  void set_prescribed(std::function<structure::ModalState(double)> state_at) {
    prescribed_ = std::move(state_at);
  }

  int n_modes() const { return integrator_.n_modes(); }
  const structure::ModalState& estimate() const { return estimate_; }
  const std::vector<real>& forces() const { return q_; }  // Q_i of the last update [SI]
  const structure::ModalIntegrator& integrator() const { return integrator_; }
  structure::ModalIntegrator& integrator() { return integrator_; }
  // Mode shapes at the wall faces (wall_surface order), in metres per unit ξ.
  const std::vector<std::vector<Vec3>>& face_shapes() const { return phi_faces_; }
  // The wall nodes and faces, and the mode shapes at the nodes ([node][mode], grid units per
  // unit ξ).
  const WallMesh& mesh() const { return mesh_; }
  const std::vector<std::vector<Vec3>>& node_shapes() const { return phi_nodes_; }

 private:
  structure::ModalIntegrator integrator_;
  FlowScales scales_;
  WallMesh mesh_;
  std::vector<std::vector<Vec3>> phi_nodes_;  // [node][mode], grid units per unit ξ
  std::vector<std::vector<Vec3>> phi_faces_;  // [mode][face], metres
  structure::ModalState estimate_;
  std::vector<real> q_;          // Q_i from the flow, last update [SI]
  std::vector<real> q_relaxed_;  // the relaxed force driving the structure
  std::vector<real> r_prev_;     // last residual of this step (Aitken)
  static constexpr double kOmegaMin = 0.1;
  double omega_ = 1;  // carried from step to step
  std::function<structure::ModalState(double)> prescribed_;
  structure::ModalState forced_;  // the prescribed state of the last accepted step
};

}  // namespace sg::coupling
