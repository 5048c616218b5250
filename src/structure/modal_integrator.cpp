#include "structure/modal_integrator.hpp"

#include <cmath>
#include <complex>

#include "core/error.hpp"

namespace sg::structure {

std::vector<ModeParams> mode_params(const ModalModel& model) {
  std::vector<ModeParams> p;
  for (const Mode& m : model.modes) p.push_back({m.omega(), m.damping, m.gen_mass});
  return p;
}

Bdf2Weights bdf2_weights(double dt, double dt_prev) {
  if (!(dt_prev > 0)) return {1, -1, 0};
  const double r = dt / dt_prev;
  return {(1 + 2 * r) / (1 + r), -(1 + r), r * r / (1 + r)};
}

ModeValue bdf_mode_step(const ModeParams& p, const Bdf2Weights& w, double dt, ModeValue now,
                        ModeValue prev, double q) {
  const double alpha = w.a0 / dt;
  const double r1 = -(w.a1 * now.xi + w.a2 * prev.xi) / dt;
  const double r2 = -(w.a1 * now.xi_dot + w.a2 * prev.xi_dot) / dt + q / p.mass;
  // [α  −1; ω²  α + 2ζω] (ξ, v) = (r1, r2)
  const double c = alpha + 2 * p.zeta * p.omega;
  const double det = alpha * c + p.omega * p.omega;
  return {(r1 * c + r2) / det, (alpha * r2 - p.omega * p.omega * r1) / det};
}

double bdf2_numerical_damping(double omega_dt) {
  const std::complex<double> ih(0, omega_dt);
  const std::complex<double> z = (2.0 + std::sqrt(1.0 + 2.0 * ih)) / (3.0 - 2.0 * ih);
  const std::complex<double> s = std::log(z);  // s Δt
  return -s.real() / std::abs(s);
}

ModalIntegrator::ModalIntegrator(std::vector<ModeParams> modes) : modes_(std::move(modes)) {
  for (std::size_t k = 0; k < modes_.size(); ++k)
    if (!(modes_[k].omega > 0) || !(modes_[k].mass > 0) || !(modes_[k].zeta >= 0))
      input_error("modal integrator: mode {} needs omega > 0, mass > 0, zeta >= 0", k + 1);
  const std::size_t n = modes_.size();
  hist_.now = {std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  hist_.prev = hist_.now;
  hist_.q.assign(n, 0.0);
}

void ModalIntegrator::set_initial(double t0, ModalState s, std::vector<double> q0) {
  const std::size_t n = modes_.size();
  if (q0.empty()) q0.assign(n, 0.0);
  if (s.xi.size() != n || s.xi_dot.size() != n || q0.size() != n)
    input_error("modal integrator: initial state needs {} values per array", n);
  hist_ = ModalHistory{t0, 0, 0, s, s, std::move(q0)};
  dt_ = 0, solved_ = false;
}

ModalState ModalIntegrator::begin_step(double dt) {
  SG_ASSERT(dt > 0);
  dt_ = dt, solved_ = false;
  ModalState pred = hist_.now;
  for (std::size_t k = 0; k < modes_.size(); ++k) {
    const ModeParams& p = modes_[k];
    const double x = hist_.now.xi[k], v = hist_.now.xi_dot[k];
    const double a = hist_.q[k] / p.mass - 2 * p.zeta * p.omega * v - p.omega * p.omega * x;
    pred.xi[k] = x + dt * v + 0.5 * dt * dt * a;
    pred.xi_dot[k] = v + dt * a;
  }
  return pred;
}

ModalState ModalIntegrator::solve(const std::vector<double>& q_np1) {
  SG_ASSERT(dt_ > 0);  // begin_step() first
  SG_ASSERT(q_np1.size() == modes_.size());
  const Bdf2Weights w = bdf2_weights(dt_, hist_.steps > 0 ? hist_.dt_prev : 0.0);
  ModalState s = hist_.now;
  for (std::size_t k = 0; k < modes_.size(); ++k) {
    const ModeValue y = bdf_mode_step(modes_[k], w, dt_, {hist_.now.xi[k], hist_.now.xi_dot[k]},
                                      {hist_.prev.xi[k], hist_.prev.xi_dot[k]}, q_np1[k]);
    s.xi[k] = y.xi, s.xi_dot[k] = y.xi_dot;
  }
  pending_ = s, pending_q_ = q_np1, solved_ = true;
  return s;
}

void ModalIntegrator::accept() {
  SG_ASSERT(solved_);  // solve() at least once in this step
  hist_.prev = hist_.now;
  hist_.now = pending_;
  hist_.q = pending_q_;
  hist_.t += dt_;
  hist_.dt_prev = dt_;
  ++hist_.steps;
  dt_ = 0, solved_ = false;
}

void ModalIntegrator::restore(const ModalHistory& h) {
  const std::size_t n = modes_.size();
  if (h.now.xi.size() != n || h.now.xi_dot.size() != n || h.prev.xi.size() != n ||
      h.prev.xi_dot.size() != n || h.q.size() != n)
    input_error(
        "modal integrator: checkpoint holds a state for another number of modes "
        "(expected {})",
        n);
  hist_ = h;
  dt_ = 0, solved_ = false;
}

}  // namespace sg::structure
