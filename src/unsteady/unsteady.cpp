#include "unsteady/unsteady.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "motion/wall_motion.hpp"
#include "solver/wall_taylor.hpp"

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
  if (up.dt <= 0 && motion.omega <= 0)
    input_error("motion: the reduced frequency must be positive");
  start();
}

UnsteadySolver::UnsteadySolver(Multigrid& mg, const Grid& base, const FlowParams& fp,
                               const ReferenceValues& ref, CoupledStructure& structure,
                               const UnsteadyParams& up)
    : mg_(mg), base_(base), current_(base), fp_(fp), ref_(ref), up_(up), structure_(&structure) {
  if (up.dt <= 0) input_error("time.dt: a coupled structure needs a positive physical step");
  start();
}

void UnsteadySolver::start() {
  dt_ = up_.dt > 0 ? up_.dt : 2 * std::numbers::pi / motion_.omega / up_.steps_per_period;
  if (up_.method == WallMethod::MovingGrid) {
    // The grid at t = 0 may be displaced (a plunge h₀ sin(ωt + φ) with φ ≠ 0): start from it, at
    // rest, with the flow as it is (exact for a translation).
    current_ = grid_at_ ? grid_at_(0) : moved_grid(base_, wall_at(0));
    std::vector<BlockGeometry> geos;
    for (std::size_t ib = 0; ib < current_.blocks.size(); ++ib)
      geos.push_back(
          compute_geometry(current_.blocks[ib], "moved grid", mg_.fine().blocks[ib].geo.active));
    mg_.set_fine_geometry(std::move(geos), current_);
  }
  grid_n_ = current_;
  for (const auto& b : mg_.fine().blocks) {
    Wn_.push_back(b.W);
    Vn_.push_back(b.geo.vol);
    dV_.emplace_back();
  }
  dVnext_ = dV_;
  Wnm1_ = Wn_;
  Vnm1_ = Vn_;
}

SurfaceMotion UnsteadySolver::wall_at(real t) const {
  return structure_ ? structure_->motion() : motion_at(motion_, t);
}

void UnsteadySolver::move_wall(real t, bool bdf2) {
  if (up_.method != WallMethod::MovingGrid) {
    const WallArrays w = transpiration_wall(base_, wall_at(t));
    mg_.set_wall_motion(w.area, w.vbn, w.centre);
    if (up_.method == WallMethod::Transpiration2)
      set_wall_displacement(mg_.fine(), w.disp, w.mean_centre);
    return;
  }
  // Moving grid: metrics at t_{n+1}, face volume rates from the swept volumes,
  //   ω = (3 δV^{n+1} − δV^n)/(2Δt) (BDF2) or δV^{n+1}/Δt (BDF1),
  // so Σ_faces ω = (3V^{n+1} − 4V^n + V^{n−1})/(2Δt): the discrete GCL of the BDF term. With a
  // coupled structure this is repeated every inner cycle, always from the grid at t_n.
  const Grid next = grid_at_ ? grid_at_(t) : moved_grid(base_, wall_at(t));
  std::vector<BlockGeometry> geos;
  for (std::size_t ib = 0; ib < next.blocks.size(); ++ib) {
    BlockGeometry g =
        compute_geometry(next.blocks[ib], "moved grid", mg_.fine().blocks[ib].geo.active);
    auto dv = swept_volumes(grid_n_.blocks[ib], next.blocks[ib], g);
    for (int d = 0; d < 3; ++d) {
      if (dv[d].empty()) continue;
      g.omega[d].resize(dv[d].size());
      const bool two = bdf2 && !dV_[ib][d].empty();
      for (std::size_t f = 0; f < dv[d].size(); ++f)
        g.omega[d][f] = two ? (3 * dv[d][f] - dV_[ib][d][f]) / (2 * dt_) : dv[d][f] / dt_;
    }
    dVnext_[ib] = std::move(dv);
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

void UnsteadySolver::extrapolate_start() {
  // W^{n+1,0} = 2 W^n − W^{n−1}: the start of the inner iterations is second-order in Δt (the
  // first-order start W^n is off by Δt ∂W/∂t), so the loads start closer to their converged values.
  // A cell where the extrapolated state is not physical (ρ or p ≤ 0, a sudden transient) starts
  // from W^n.
  for (std::size_t ib = 0; ib < mg_.fine().blocks.size(); ++ib) {
    FlowBlock& b = mg_.fine().blocks[ib];
    const Layout& L = b.lay();
    const Field &wn = Wn_[ib], &wm = Wnm1_[ib];
    par::for_each(L.interior(), [&](int i, int j, int k) {
      const long c = L.idx(i, j, k);
      const State w = 2.0 * wn.at(c) - wm.at(c);
      b.W.set(c, w.density() > 0 && pressure(w, fp_.gas) > 0 ? w : wn.at(c));
    });
  }
}

void UnsteadySolver::shift_history() {
  grid_n_ = current_;
  std::swap(dV_, dVnext_);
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
  if (structure_) structure_->begin_step(t, dt_);
  move_wall(t, bdf2);
  set_time_source(bdf2);
  StepRecord rec;
  rec.step = n_ + 1;
  rec.time = t;
  rec.alpha_deg = up_.alpha_mean_deg + motion_.pitch(t) * 180 / std::numbers::pi;
  rec.plunge = motion_.plunge(t);
  if (bdf2) extrapolate_start();
  if (up_.method == WallMethod::Transpiration2) freeze_wall_taylor(mg_.fine());  // T.14
  real first = 0;
  Forces prev;
  for (int it = 1; it <= up_.inner_cycles; ++it) {
    const real r = mg_.cycle();
    check_state(mg_.fine(), fp_.gas);
    rec.forces = integrate_forces(mg_.fine(), fp_, ref_);
    if (it == 1) first = r;
    rec.inner = it;
    rec.inner_drop = r > 0 && first > 0 ? std::log10(first / r) : 0;
    bool structure_settled = true;
    if (structure_) {
      // The loads of this cycle give the structure's next estimate, and the wall follows it.
      structure_settled = structure_->update(mg_.fine(), fp_) < up_.structure_tol;
      move_wall(t, bdf2);
    }
    const bool forces_settled = it > 2 && std::abs(rec.forces.CL - prev.CL) < up_.force_tol &&
                                std::abs(rec.forces.CM - prev.CM) < up_.force_tol;
    prev = rec.forces;
    if ((rec.inner_drop >= up_.inner_drop || forces_settled) && structure_settled) break;
  }
  shift_history();
  if (structure_) {
    structure_->end_step();
    rec.structure = structure_->record();
  }
  ++n_;
  return rec;
}

UnsteadyResult UnsteadySolver::run(const StepMonitor& monitor, const StepHook& hook,
                                   const StepControl& control) {
  // The run state lives in members, so that a run restored from a checkpoint goes on from it.
  UnsteadyResult& res = res_;
  res.stopped = false;
  // Elapsed time goes on from that of a restored run.
  const real before = res.steps.empty() ? 0 : res.steps.back().seconds;
  const auto t0 = std::chrono::steady_clock::now() -
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<real>(before));
  const int n = up_.steps_per_period;
  SurfaceHarmonics& h = res.harmonics;
  if (!started_) {
    h.points = wall_surface(mg_.fine(), fp_);  // positions and normals of the mean wall (t = 0)
    // Fourier sums of the period under way; kept from the last complete period.
    sum_mean_.assign(h.points.size(), 0.0);
    sum_re_.assign(h.points.size(), 0.0);
    sum_im_.assign(h.points.size(), 0.0);
    started_ = true;
  }
  std::vector<real>&mean = sum_mean_, &re = sum_re_, &im = sum_im_;
  const bool forced = motion_.omega > 0;  // periodic forcing: harmonics and periodicity
  const int steps = up_.max_steps > 0 ? up_.max_steps : n * up_.periods;
  const int first = n_;
  for (int s = n_; s < steps && !res.periodic; ++s) {
    // Between two steps of this call: checkpoints, a clean stop.
    if (s > first && control && !control(res.steps.back())) {
      res.stopped = true;
      break;
    }
    StepRecord rec = step();
    rec.seconds = std::chrono::duration<real>(std::chrono::steady_clock::now() - t0).count();
    res.steps.push_back(rec);
    if (monitor) monitor(rec, up_);
    if (hook) hook(rec, mg_.fine());
    if (!forced) continue;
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

UnsteadyState UnsteadySolver::save_state() const {
  UnsteadyState s;
  s.step = n_;
  s.Wn = Wn_;
  s.Wnm1 = Wnm1_;
  s.Vn = Vn_;
  s.Vnm1 = Vnm1_;
  s.dV = dV_;
  if (up_.method == WallMethod::MovingGrid)
    for (const auto& b : grid_n_.blocks) s.nodes.push_back(b.nodes);
  s.steps = res_.steps;
  s.periods = res_.periods;
  s.periodic = res_.periodic;
  s.harmonics = res_.harmonics;
  s.sum_mean = sum_mean_;
  s.sum_re = sum_re_;
  s.sum_im = sum_im_;
  if (structure_) s.structure = structure_->save();
  return s;
}

void UnsteadySolver::restore_state(const UnsteadyState& s) {
  if (structure_) structure_->restore(s.structure);
  const std::size_t nb = mg_.fine().blocks.size();
  SG_ASSERT(s.Wn.size() == nb && s.Wnm1.size() == nb && s.Vn.size() == nb && s.Vnm1.size() == nb &&
            s.dV.size() == nb);
  SG_ASSERT(up_.method != WallMethod::MovingGrid || s.nodes.size() == nb);
  for (std::size_t ib = 0; ib < nb; ++ib) {
    const std::size_t size = mg_.fine().blocks[ib].W.c[0].size();
    for (int q = 0; q < NVAR; ++q)
      SG_ASSERT(s.Wn[ib].c[q].size() == size && s.Wnm1[ib].c[q].size() == size);
    SG_ASSERT(s.Vn[ib].size() == size && s.Vnm1[ib].size() == size);
    if (up_.method == WallMethod::MovingGrid)
      SG_ASSERT(s.nodes[ib].size() == base_.blocks[ib].nodes.size());
  }
  n_ = s.step;
  Wn_ = s.Wn;
  Wnm1_ = s.Wnm1;
  Vn_ = s.Vn;
  Vnm1_ = s.Vnm1;
  dV_ = s.dV;
  for (std::size_t ib = 0; ib < nb; ++ib) mg_.fine().blocks[ib].W = Wn_[ib];
  if (up_.method == WallMethod::MovingGrid) {
    current_ = base_;
    std::vector<BlockGeometry> geos;
    for (std::size_t ib = 0; ib < nb; ++ib) {
      current_.blocks[ib].nodes = s.nodes[ib];
      geos.push_back(
          compute_geometry(current_.blocks[ib], "moved grid", mg_.fine().blocks[ib].geo.active));
    }
    mg_.set_fine_geometry(std::move(geos), current_);
    grid_n_ = current_;
  }
  res_ = UnsteadyResult{};
  res_.steps = s.steps;
  res_.periods = s.periods;
  res_.periodic = s.periodic;
  res_.harmonics = s.harmonics;
  sum_mean_ = s.sum_mean;
  sum_re_ = s.sum_re;
  sum_im_ = s.sum_im;
  started_ = s.step > 0 || !s.harmonics.points.empty();
  // A transpiration wall lives in the boundary arrays, not in the state: set it as step n left it
  // (a moving grid's wall is in the nodes restored above). The next step sets it anew; a run
  // restarted at its end takes no step and reports this wall.
  if (up_.method != WallMethod::MovingGrid && n_ > 0) move_wall(n_ * dt_, true);
}

}  // namespace sg
