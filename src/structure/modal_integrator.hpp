// Time integration of the modal equations (docs/structure.md §3)
//   ξ_i'' + 2ζ_i ω_i ξ_i' + ω_i² ξ_i = Q_i(t) / m_i,
// as the first-order system y = (ξ, v = ξ'), y' = A y + b Q with A = [0 1; −ω² −2ζω], b = (0, 1/m),
// by BDF2 (BDF1 on the first step, variable-step coefficients otherwise), implicit in Q^{n+1}, so
// that the flow solver can call solve() once per dual-time sub-iteration with its latest force.
#pragma once
#include <vector>

#include "structure/modal.hpp"

namespace sg::structure {

struct ModeParams {
  double omega = 1;  // ω [rad/s]
  double zeta = 0;   // ζ
  double mass = 1;   // generalised mass m
};

std::vector<ModeParams> mode_params(const ModalModel& model);

// Modal displacement and velocity of all modes at one time level.
struct ModalState {
  std::vector<double> xi, xi_dot;
};

// Everything the integrator needs to continue bit-exactly (a checkpoint stores this verbatim).
struct ModalHistory {
  double t = 0;           // time of level n [s]
  double dt_prev = 0;     // t^n − t^{n−1}; 0 before the first step (BDF1 then)
  long steps = 0;         // accepted steps
  ModalState now;         // level n
  ModalState prev;        // level n−1 (meaningful when steps > 0)
  std::vector<double> q;  // generalised force Q^n of the last accepted step (or the initial one)
};

// Variable-step BDF2 weights: y'^{n+1} ≈ (a0 y^{n+1} + a1 y^n + a2 y^{n−1}) / Δt with
// r = Δt/Δt_prev: a0 = (1+2r)/(1+r), a1 = −(1+r), a2 = r²/(1+r) (1.5, −2, 0.5 for r = 1);
// BDF1 (a0 = 1, a1 = −1, a2 = 0) when there is no previous level.
struct Bdf2Weights {
  double a0 = 1, a1 = -1, a2 = 0;
};
Bdf2Weights bdf2_weights(double dt, double dt_prev);

// One mode, one implicit step: solves
//   a0/Δt ξ − v              = −(a1 ξ^n + a2 ξ^{n−1})/Δt
//   ω² ξ + (a0/Δt + 2ζω) v   = −(a1 v^n + a2 v^{n−1})/Δt + Q/m
// in closed form (Cramer's rule; the determinant α(α+2ζω) + ω² with α = a0/Δt is > 0).
struct ModeValue {
  double xi = 0, xi_dot = 0;
};
ModeValue bdf_mode_step(const ModeParams& p, const Bdf2Weights& w, double dt, ModeValue now,
                        ModeValue prev, double q);

// The damping ratio that constant-step BDF2 adds to an undamped oscillator of ω at the step Δt:
// the principal root of (3 − 2iωΔt) z² − 4z + 1 = 0 as z = exp(sΔt), ζ = −Re s/|s|; about
// (ωΔt)³/4 for small ωΔt (7e-4 at 44 steps per period, 0.028 at 11). A flutter branch whose
// aerodynamic damping is smaller than this at its frequency is hidden by the step.
double bdf2_numerical_damping(double omega_dt);

class ModalIntegrator {
 public:
  explicit ModalIntegrator(std::vector<ModeParams> modes);
  explicit ModalIntegrator(const ModalModel& model) : ModalIntegrator(mode_params(model)) {}

  int n_modes() const { return int(modes_.size()); }
  const std::vector<ModeParams>& modes() const { return modes_; }

  // Initial state at time t0 with the force acting then (used only by the predictor).
  void set_initial(double t0, ModalState s, std::vector<double> q0 = {});

  // Starts the step t^n → t^{n+1} = t^n + Δt and returns the second-order predictor
  //   ξ* = ξ^n + Δt v^n + ½Δt² a^n,  v* = v^n + Δt a^n,  a^n = Q^n/m − 2ζω v^n − ω² ξ^n.
  ModalState begin_step(double dt);
  // State at t^{n+1} for the force Q^{n+1} (one value per mode). No effect on the history:
  // may be called any number of times per step; the last result is what accept() commits.
  ModalState solve(const std::vector<double>& q_np1);
  // Commits the last solve() of this step as level n+1.
  void accept();

  double time() const { return hist_.t; }
  const ModalState& state() const { return hist_.now; }
  const ModalHistory& history() const { return hist_; }
  // Save / restore for checkpoints: the plain struct, copied bit for bit.
  ModalHistory save() const { return hist_; }
  void restore(const ModalHistory& h);

 private:
  std::vector<ModeParams> modes_;
  ModalHistory hist_;
  double dt_ = 0;  // Δt of the step in progress (0: none)
  bool solved_ = false;
  ModalState pending_;
  std::vector<double> pending_q_;
};

}  // namespace sg::structure
