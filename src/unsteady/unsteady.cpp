#include "unsteady/unsteady.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "motion/wall_motion.hpp"

namespace sg {

UnsteadySolver::UnsteadySolver(Multigrid& mg, const Grid& base, const FlowParams& fp,
                               const ReferenceValues& ref, const PrescribedMotion& motion,
                               const UnsteadyParams& up, GridAtTime grid_at)
    : mg_(mg),
      base_(base),
      current_(base),
      fp_(fp),
      ref_(ref),
      motion_(motion),
      up_(up),
      grid_at_(std::move(grid_at)) {
  if (!grid_at_) grid_at_ = [this](real t) { return moved_grid(base_, motion_, t); };
  if (motion.omega <= 0) input_error("motion: the reduced frequency must be positive");
  dt_ = 2 * std::numbers::pi / motion.omega / up.steps_per_period;
  if (up_.method == WallMethod::MovingGrid) {
    // The grid at t = 0 may be displaced (a plunge h₀ sin(ωt + φ) with φ ≠ 0): start from it, at
    // rest, with the flow as it is (exact for a translation).
    current_ = grid_at_(0);
    std::vector<BlockGeometry> geos;
    for (std::size_t ib = 0; ib < current_.blocks.size(); ++ib)
      geos.push_back(
          compute_geometry(current_.blocks[ib], "moved grid", mg_.fine().blocks[ib].geo.active));
    mg_.set_fine_geometry(std::move(geos), current_);
  }
  for (const auto& b : mg_.fine().blocks) {
    Wn_.push_back(b.W);
    Vn_.push_back(b.geo.vol);
    dV_.emplace_back();
  }
  Wnm1_ = Wn_;
  Vnm1_ = Vn_;
}

void UnsteadySolver::move_wall(real t, bool bdf2) {
  if (up_.method == WallMethod::Transpiration) {
    const WallArrays w = transpiration_wall(base_, motion_, t);
    mg_.set_wall_motion(w.area, w.vbn, w.centre);
    return;
  }
  // Moving grid: metrics at t_{n+1}, face volume rates from the swept volumes,
  //   ω = (3 δV^{n+1} − δV^n)/(2Δt) (BDF2) or δV^{n+1}/Δt (BDF1),
  // so Σ_faces ω = (3V^{n+1} − 4V^n + V^{n−1})/(2Δt): the discrete GCL of the BDF term.
  const Grid next = grid_at_(t);
  std::vector<BlockGeometry> geos;
  for (std::size_t ib = 0; ib < next.blocks.size(); ++ib) {
    BlockGeometry g =
        compute_geometry(next.blocks[ib], "moved grid", mg_.fine().blocks[ib].geo.active);
    auto dv = swept_volumes(current_.blocks[ib], next.blocks[ib], g);
    for (int d = 0; d < 3; ++d) {
      if (dv[d].empty()) continue;
      g.omega[d].resize(dv[d].size());
      const bool two = bdf2 && !dV_[ib][d].empty();
      for (std::size_t f = 0; f < dv[d].size(); ++f)
        g.omega[d][f] = two ? (3 * dv[d][f] - dV_[ib][d][f]) / (2 * dt_) : dv[d][f] / dt_;
    }
    dV_[ib] = std::move(dv);
    geos.push_back(std::move(g));
  }
  mg_.set_fine_geometry(std::move(geos), next);
  current_ = next;
}

void UnsteadySolver::set_time_source(bool bdf2) {
  // R* = R + c V^{n+1} W + Q with Q = (−4 V^n W^n + V^{n−1} W^{n−1})/(2Δt), c = 3/(2Δt) (BDF2),
  // or Q = −V^n W^n/Δt, c = 1/Δt (BDF1).
  for (std::size_t ib = 0; ib < mg_.fine().blocks.size(); ++ib) {
    FlowBlock& b = mg_.fine().blocks[ib];
    const Layout& L = b.lay();
    if (b.Q.c[0].empty()) b.Q.resize(L.size);
    const Field &wn = Wn_[ib], &wm = Wnm1_[ib];
    const std::vector<real>&vn = Vn_[ib], &vm = Vnm1_[ib];
    par::for_each(L.interior(), [&](int i, int j, int k) {
      const long c = L.idx(i, j, k);
      for (int q = 0; q < NVAR; ++q)
        b.Q.c[q][c] = bdf2 ? (-4 * vn[c] * wn.c[q][c] + vm[c] * wm.c[q][c]) / (2 * dt_)
                           : -vn[c] * wn.c[q][c] / dt_;
    });
  }
  mg_.set_time_terms(bdf2 ? 1.5 / dt_ : 1 / dt_);
}

void UnsteadySolver::shift_history() {
  for (std::size_t ib = 0; ib < mg_.fine().blocks.size(); ++ib) {
    std::swap(Wnm1_[ib], Wn_[ib]);
    std::swap(Vnm1_[ib], Vn_[ib]);
    Wn_[ib] = mg_.fine().blocks[ib].W;
    Vn_[ib] = mg_.fine().blocks[ib].geo.vol;
  }
}

StepRecord UnsteadySolver::step() {
  const bool bdf2 = n_ >= 1;
  const real t = (n_ + 1) * dt_;
  move_wall(t, bdf2);
  set_time_source(bdf2);
  StepRecord rec;
  rec.step = n_ + 1;
  rec.time = t;
  rec.alpha_deg = up_.alpha_mean_deg + motion_.pitch(t) * 180 / std::numbers::pi;
  rec.plunge = motion_.plunge(t);
  real first = 0;
  Forces prev;
  for (int it = 1; it <= up_.inner_cycles; ++it) {
    const real r = mg_.cycle();
    check_state(mg_.fine(), fp_.gas);
    fill_ghosts(mg_.fine(), fp_);
    rec.forces = integrate_forces(mg_.fine(), fp_, ref_);
    if (it == 1) first = r;
    rec.inner = it;
    rec.inner_drop = r > 0 && first > 0 ? std::log10(first / r) : 0;
    const bool forces_settled = it > 2 && std::abs(rec.forces.CL - prev.CL) < up_.force_tol &&
                                std::abs(rec.forces.CM - prev.CM) < up_.force_tol;
    prev = rec.forces;
    if (rec.inner_drop >= up_.inner_drop || forces_settled) break;
  }
  shift_history();
  ++n_;
  return rec;
}

UnsteadyResult UnsteadySolver::run(const StepMonitor& monitor, const StepHook& hook) {
  UnsteadyResult res;
  const auto t0 = std::chrono::steady_clock::now();
  const int n = up_.steps_per_period;
  SurfaceHarmonics& h = res.harmonics;
  h.points = wall_surface(mg_.fine(), fp_);  // positions and normals of the mean wall (t = 0)
  // Fourier sums of the period under way; kept from the last complete period.
  std::vector<real> mean(h.points.size()), re(h.points.size()), im(h.points.size());
  for (int s = 0; s < n * up_.periods; ++s) {
    StepRecord rec = step();
    rec.seconds = std::chrono::duration<real>(std::chrono::steady_clock::now() - t0).count();
    res.steps.push_back(rec);
    if (monitor) monitor(rec, up_);
    if (hook) hook(rec, mg_.fine());
    {
      // Fourier sums over the last period (steps at t = (s+1)Δt cover one period exactly).
      const std::vector<SurfacePoint> pts = wall_surface(mg_.fine(), fp_);
      const real ph = motion_.omega * rec.time;
      for (std::size_t p = 0; p < pts.size(); ++p) {
        mean[p] += pts[p].cp / n;
        re[p] += 2 * pts[p].cp * std::sin(ph) / n;
        im[p] += 2 * pts[p].cp * std::cos(ph) / n;
      }
    }
    if ((s + 1) % n != 0) continue;
    // A period is complete: keep its harmonics, then test the periodicity of CL.
    res.periods = (s + 1) / n;
    h.mean = mean;
    h.re = re;
    h.im = im;
    std::fill(mean.begin(), mean.end(), 0.0);
    std::fill(re.begin(), re.end(), 0.0);
    std::fill(im.begin(), im.end(), 0.0);
    if (res.periods < 2) continue;
    real lo = 1e300, hi = -1e300, change = 0;
    for (int k = s + 1 - n; k <= s; ++k) {
      lo = std::min(lo, res.steps[k].forces.CL);
      hi = std::max(hi, res.steps[k].forces.CL);
      change = std::max(change, std::abs(res.steps[k].forces.CL - res.steps[k - n].forces.CL));
    }
    res.periodic = hi > lo && change < up_.periodic_tol * 0.5 * (hi - lo);
    if (res.periodic) break;
  }
  res.seconds = std::chrono::duration<real>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace sg
