#include "unsteady/unsteady.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace sg {

UnsteadySolver::UnsteadySolver(Multigrid& mg, const Grid& base, const FlowParams& fp,
                               const ReferenceValues& ref, const PrescribedMotion& motion,
                               const UnsteadyParams& up, GridAtTime grid_at)
    : mg_(mg),
      wall_(make_wall_model(up.method, base, std::move(grid_at))),
      fp_(fp),
      ref_(ref),
      motion_(motion),
      up_(up) {
  if (up.dt <= 0 && motion.omega <= 0)
    input_error("motion: the reduced frequency must be positive");
  start();
}

UnsteadySolver::UnsteadySolver(Multigrid& mg, const Grid& base, const FlowParams& fp,
                               const ReferenceValues& ref, CoupledStructure& structure,
                               const UnsteadyParams& up)
    : mg_(mg),
      wall_(make_wall_model(up.method, base, nullptr)),
      fp_(fp),
      ref_(ref),
      up_(up),
      structure_(&structure) {
  if (up.dt <= 0) input_error("time.dt: a coupled structure needs a positive physical step");
  start();
}

void UnsteadySolver::start() {
  dt_ = up_.dt > 0 ? up_.dt : 2 * std::numbers::pi / motion_.omega / up_.steps_per_period;
  wall_->start(mg_, wall_at(0));
  // Another rank's block: its arrays stay empty here.
  const Level& f = mg_.fine();
  for (std::size_t ib = 0; ib < f.blocks.size(); ++ib) {
    Wn_.push_back(f.blocks[ib].W);
    Vn_.push_back(f.mine(int(ib)) ? f.blocks[ib].geo.vol : std::vector<real>{});
  }
  Wnm1_ = Wn_;
  Vnm1_ = Vn_;
}

SurfaceMotion UnsteadySolver::wall_at(real t) const {
  return structure_ ? structure_->motion() : motion_at(motion_, t);
}

void UnsteadySolver::set_time_source(bool bdf2) {
  // R* = R + c V^{n+1} W + Q with Q = (−4 V^n W^n + V^{n−1} W^{n−1})/(2Δt), c = 3/(2Δt) (BDF2),
  // or Q = −V^n W^n/Δt, c = 1/Δt (BDF1).
  const std::size_t nb = mg_.fine().blocks.size();
  Q_.resize(nb);
  for (std::size_t ib = 0; ib < nb; ++ib) {
    if (!mg_.fine().mine(int(ib))) continue;
    const Layout& L = mg_.fine().blocks[ib].lay();
    Field& Q = Q_[ib];
    if (Q.c[0].empty()) Q.resize(L.size);
    const Field &wn = Wn_[ib], &wm = Wnm1_[ib];
    const std::vector<real>&vn = Vn_[ib], &vm = Vnm1_[ib];
    par::for_each(L.interior(), [&](int i, int j, int k) {
      const long c = L.idx(i, j, k);
      for (int q = 0; q < NVAR; ++q)
        Q.c[q][c] = bdf2 ? (-4 * vn[c] * wn.c[q][c] + vm[c] * wm.c[q][c]) / (2 * dt_)
                         : -vn[c] * wn.c[q][c] / dt_;
    });
  }
  mg_.set_time_terms(bdf2 ? 1.5 / dt_ : 1 / dt_, Q_);
}

void UnsteadySolver::extrapolate_start() {
  // W^{n+1,0} = 2 W^n − W^{n−1}: the start of the inner iterations is second-order in Δt (the
  // first-order start W^n is off by Δt ∂W/∂t), so the loads start closer to their converged values.
  // A cell where the extrapolated state is not physical (ρ or p ≤ 0, a sudden transient) starts
  // from W^n.
  for (std::size_t ib = 0; ib < mg_.fine().blocks.size(); ++ib) {
    if (!mg_.fine().mine(int(ib))) continue;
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
  wall_->accept();
  for (std::size_t ib = 0; ib < mg_.fine().blocks.size(); ++ib) {
    if (!mg_.fine().mine(int(ib))) continue;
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
  wall_->move(mg_, t, dt_, wall_at(t), bdf2);
  set_time_source(bdf2);
  StepRecord rec;
  rec.step = n_ + 1;
  rec.time = t;
  rec.alpha_deg = up_.alpha_mean_deg + motion_.pitch(t) * 180 / std::numbers::pi;
  rec.plunge = motion_.plunge(t);
  if (bdf2) extrapolate_start();
  wall_->begin_iterations(mg_);
  // The extrapolated start carries the error the last step left, amplified by up to
  // |2 − z⁻¹| ≤ 3: settled forces end the iterations only once the residual has dropped by at
  // least that factor, else errors the loads do not see (the far field) grow from step to step.
  const real min_drop = bdf2 ? std::log10(3.0) : 0.0;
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
      wall_->move(mg_, t, dt_, wall_at(t), bdf2);
    }
    const bool forces_settled = it > 2 && rec.inner_drop >= min_drop &&
                                std::abs(rec.forces.CL - prev.CL) < up_.force_tol &&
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
  wall_->save(s);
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
  SG_ASSERT(s.Wn.size() == nb && s.Wnm1.size() == nb && s.Vn.size() == nb && s.Vnm1.size() == nb);
  n_ = s.step;
  Wn_ = s.Wn;
  Wnm1_ = s.Wnm1;
  Vn_ = s.Vn;
  Vnm1_ = s.Vnm1;
  for (std::size_t ib = 0; ib < nb; ++ib) {
    if (!mg_.fine().mine(int(ib))) {  // another rank's block (the state read from a file has all)
      Wn_[ib] = Wnm1_[ib] = Field{};
      Vn_[ib].clear();
      Vnm1_[ib].clear();
      continue;
    }
    const std::size_t size = mg_.fine().blocks[ib].W.c[0].size();
    for (int q = 0; q < NVAR; ++q)
      SG_ASSERT(s.Wn[ib].c[q].size() == size && s.Wnm1[ib].c[q].size() == size);
    SG_ASSERT(s.Vn[ib].size() == size && s.Vnm1[ib].size() == size);
  }
  mg_.set_solution(Wn_);
  res_ = UnsteadyResult{};
  res_.steps = s.steps;
  res_.periods = s.periods;
  res_.periodic = s.periodic;
  res_.harmonics = s.harmonics;
  sum_mean_ = s.sum_mean;
  sum_re_ = s.sum_re;
  sum_im_ = s.sum_im;
  started_ = s.step > 0 || !s.harmonics.points.empty();
  wall_->restore(mg_, s, wall_at(n_ * dt_), dt_);
}

}  // namespace sg
