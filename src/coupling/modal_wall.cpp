#include "coupling/modal_wall.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "solver/forces.hpp"

namespace sg::coupling {

ModalWall::ModalWall(const structure::ModalModel& model, const Grid& base, const Level& fine,
                     const FlowScales& scales, const structure::ModalState& start,
                     const structure::TpsOptions& tps)
    : integrator_(model), scales_(scales), mesh_(base, fine), estimate_(start) {
  structure::check_modal(model, "structure");
  const int n = int(model.modes.size());
  if (int(start.xi.size()) != n || int(start.xi_dot.size()) != n)
    throw std::logic_error("ModalWall: the initial state must have one value per mode");
  // Shapes at the wall nodes (the material points the wall motion is asked for), in grid units.
  const std::vector<Vec3>& nodes = mesh_.nodes();
  std::vector<Vec3> nodes_m(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) nodes_m[i] = scales.length * nodes[i];
  const structure::ModalModel at_nodes = structure::interpolate_modes(model, nodes_m, tps);
  phi_nodes_.assign(nodes.size(), std::vector<Vec3>(n));
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int m = 0; m < n; ++m) phi_nodes_[i][m] = (1 / scales.length) * at_nodes.modes[m].shape[i];
  // Shapes at the wall face centres of the mean wall, for the generalised forces.
  std::vector<Vec3> centres_m;
  for (const Vec3& x : wall_face_centres(fine)) centres_m.push_back(scales.length * x);
  const structure::ModalModel at_faces = structure::interpolate_modes(model, centres_m, tps);
  phi_faces_.resize(n);
  for (int m = 0; m < n; ++m) phi_faces_[m] = at_faces.modes[m].shape;
  integrator_.set_initial(0.0, start);
  q_.assign(n, 0.0);
}

void ModalWall::begin_step(real t, real dt) {
  if (prescribed_) {
    estimate_ = prescribed_(t * scales_.time());
    return;
  }
  estimate_ = integrator_.begin_step(dt * scales_.time());
  r_prev_.clear();  // the relaxed force carries over from the last step
}

SurfaceMotion ModalWall::motion() const {
  // d = Σ ξ_i φ_i (grid units), q_b = Σ ξ_i' φ_i / a∞ (flow units).
  const auto sum = [this](const std::vector<double>& c, double scale) {
    return [this, c, scale](Vec3 x0) {
      const std::vector<Vec3>& phi = phi_nodes_[mesh_.index(x0)];
      Vec3 d{};
      for (std::size_t m = 0; m < c.size(); ++m) d += (scale * c[m]) * phi[m];
      return d;
    };
  };
  return {sum(estimate_.xi, 1.0), sum(estimate_.xi_dot, scales_.length / scales_.a), false};
}

real ModalWall::update(const Level& fine, const FlowParams& fp) {
  // Q_i = −Σ_f (p − p∞) S_f·φ_i: flow units × ρ∞a∞² (pressure) × length² (area).
  q_ = generalised_forces(fine, fp, phi_faces_);
  const double to_si = scales_.pressure() * scales_.length * scales_.length;
  for (auto& q : q_) q *= to_si;
  if (prescribed_) return 0;  // forced motion: nothing to iterate
  // One flow cycle and one structural solve are a fixed-point iteration whose gain can exceed one
  // (in pseudo time the flow answers a wall velocity with an acoustic pressure ρ∞a∞Δq_b), so the
  // force that drives the structure is relaxed, Q* ← Q* + ω (Q − Q*), with Aitken's ω from the
  // last two residuals measured as displacements, r = ξ(Q) − ξ(Q*) (Irons & Tuck 1969).
  const int n = n_modes();
  if (q_relaxed_.empty()) q_relaxed_ = q_;
  const structure::ModalState full = integrator_.solve(q_);
  const structure::ModalState held = integrator_.solve(q_relaxed_);
  std::vector<double> r(n);
  for (int m = 0; m < n; ++m) r[m] = full.xi[m] - held.xi[m];
  if (!r_prev_.empty()) {
    double num = 0, den = 0;
    for (int m = 0; m < n; ++m) {
      const double dr = r[m] - r_prev_[m];
      num += r_prev_[m] * dr;
      den += dr * dr;
    }
    if (den > 0) omega_ = std::clamp(-omega_ * num / den, kOmegaMin, 1.0);
  }
  r_prev_ = r;
  for (int m = 0; m < n; ++m) q_relaxed_[m] += omega_ * (q_[m] - q_relaxed_[m]);
  const structure::ModalState next = integrator_.solve(q_relaxed_);
  // Converged when the force of this cycle would not move the structure: the unrelaxed residual
  // (a small relaxed step says nothing when ω is small).
  double change = 0, size = 0;
  for (int m = 0; m < n; ++m) {
    change = std::max(change, std::abs(r[m]));
    size = std::max(size, std::abs(next.xi[m]));
  }
  estimate_ = next;
  return size > 0 ? change / size : change;
}

void ModalWall::end_step() {
  if (prescribed_) {
    forced_ = estimate_;
    return;
  }
  integrator_.accept();
  estimate_ = integrator_.state();
}

// Layout: t, Δt_prev, steps, ξ^n, ξ'^n, ξ^{n−1}, ξ'^{n−1}, Q^n (the integrator's history), then
// Q (last loads), Q* (relaxed force) and ω; n values per vector.
std::vector<real> ModalWall::save() const {
  const structure::ModalHistory h = integrator_.save();
  std::vector<real> s{h.t, h.dt_prev, real(h.steps)};
  const int n = n_modes();
  auto put = [&](const std::vector<double>& v) {
    for (int m = 0; m < n; ++m) s.push_back(m < int(v.size()) ? v[m] : 0.0);
  };
  for (const auto* v :
       {&h.now.xi, &h.now.xi_dot, &h.prev.xi, &h.prev.xi_dot, &h.q, &q_, &q_relaxed_})
    put(*v);
  s.push_back(q_relaxed_.empty() ? 0.0 : 1.0);
  s.push_back(omega_);
  return s;
}

void ModalWall::restore(const std::vector<real>& s) {
  const int n = n_modes();
  if (int(s.size()) != 3 + 7 * n + 2)
    input_error(
        "restart: the checkpoint's structural state has {} values, expected {} for {} modes",
        s.size(), 3 + 7 * n + 2, n);
  structure::ModalHistory h;
  h.t = s[0];
  h.dt_prev = s[1];
  h.steps = long(s[2]);
  std::size_t k = 3;
  auto get = [&](std::vector<double>& v) {
    v.assign(s.begin() + k, s.begin() + k + n);
    k += n;
  };
  get(h.now.xi);
  get(h.now.xi_dot);
  get(h.prev.xi);
  get(h.prev.xi_dot);
  get(h.q);
  get(q_);
  get(q_relaxed_);
  if (s[k] == 0) q_relaxed_.clear();
  omega_ = s[k + 1];
  integrator_.restore(h);
  estimate_ = integrator_.state();
  r_prev_.clear();
}

std::vector<real> ModalWall::record() const {
  const structure::ModalState& st = prescribed_ ? forced_ : integrator_.state();
  std::vector<real> r = st.xi;
  r.insert(r.end(), st.xi_dot.begin(), st.xi_dot.end());
  r.insert(r.end(), q_.begin(), q_.end());
  return r;
}

std::vector<std::string> ModalWall::record_names(int n) {
  std::vector<std::string> names;
  for (const char* what : {"xi", "xi_dot", "Q"})
    for (int m = 1; m <= n; ++m) names.push_back(what + std::to_string(m));
  return names;
}

}  // namespace sg::coupling
