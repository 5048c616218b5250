// Unsteady flow by dual time stepping (DESIGN.md §3): BDF2 in physical time (BDF1 for the first
// step), every step a steady problem in pseudo time solved by the RK/multigrid machinery, with the
// wall moving either with the grid (the reference method, ALE with the discrete GCL) or through
// the transpiration condition on the grid that never moves (the paper's method).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "motion/surface_motion.hpp"
#include "solver/multigrid.hpp"
#include "solver/steady.hpp"
#include "unsteady/wall_model.hpp"

namespace sg {

struct UnsteadyParams {
  WallMethod method = WallMethod::MovingGrid;
  int steps_per_period = 32;
  int periods = 3;        // the most periods to run
  real periodic_tol = 0;  // stop once max|CL(t) − CL(t − T)| over a period < tol × CL amplitude
  int inner_cycles = 40;      // cap on pseudo-time cycles per physical step
  real inner_drop = 3;        // stop the inner iterations after this many orders ...
  real force_tol = 1e-6;      // ... or when |ΔCL| and |ΔCM| between inner cycles fall below this
  real alpha_mean_deg = 0;    // the free-stream incidence (for the α(t) history)
  real dt = 0;                // physical step; 0 = one period of the motion / steps_per_period
  int max_steps = 0;          // steps to run when > 0 (instead of periods × steps_per_period)
  real structure_tol = 1e-6;  // with a coupled structure: the inner iterations also need the
                              // change of its state between cycles below this (relative)
};

// A structure that moves with the flow (the aeroelastic coupling, DESIGN.md §4): inside every
// physical step it is asked for the wall motion of its current estimate of t_{n+1}, and after
// every inner cycle it is given the flow to update that estimate (structure and flow converge
// together in the dual-time sub-iterations, so the coupled scheme keeps the order of BDF2).
class CoupledStructure {
 public:
  virtual ~CoupledStructure() = default;
  // A new physical step to t (non-dimensional) of size dt: history shifted, predictor set.
  virtual void begin_step(real t, real dt) = 0;
  // The wall at the current estimate of t_{n+1}.
  virtual SurfaceMotion motion() const = 0;
  // New estimate from the loads of the flow on `fine`; returns the relative change of the state.
  virtual real update(const Level& fine, const FlowParams& fp) = 0;
  // The step is accepted (the estimate becomes the state at t_{n+1}).
  virtual void end_step() = 0;
  // The state to record per step (e.g. generalised coordinates), and its column names.
  virtual std::vector<real> record() const = 0;
  virtual std::vector<std::string> record_names() const = 0;
  // Everything needed to continue bit for bit after the last accepted step (checkpoints).
  virtual std::vector<real> save() const = 0;
  virtual void restore(const std::vector<real>& state) = 0;
};

struct StepRecord {
  int step = 0;
  real time = 0, alpha_deg = 0, plunge = 0;
  Forces forces;
  int inner = 0;
  real inner_drop = 0;
  real seconds = 0;
  std::vector<real> structure;  // CoupledStructure::record() after the step
};

// Fourier sums of the wall Cp over the last complete period: Cp ≈ mean + re sin ωt + im cos ωt,
// "re" in phase with the motion.
struct SurfaceHarmonics {
  std::vector<SurfacePoint> points;  // the mean wall (t = 0): positions, normals, steady Cp
  std::vector<real> mean, re, im;
};

struct UnsteadyResult {
  std::vector<StepRecord> steps;
  int periods = 0;        // periods run
  bool periodic = false;  // the periodicity criterion was met
  SurfaceHarmonics harmonics;
  real seconds = 0;
  bool stopped = false;  // the control callback ended the run early
};

// Everything an unsteady run carries from one physical step to the next, besides what the
// multigrid holds (Multigrid::circulation): restoring it continues the run bit for bit. A plain
// struct of vectors, so that a checkpoint stores it field by field (io/checkpoint.cpp); the state
// of a coupled structure belongs here too.
struct UnsteadyState {
  int step = 0;                                      // completed physical steps n
  std::vector<Field> Wn, Wnm1;                       // fine-level states at t_n, t_{n−1}
  std::vector<std::vector<real>> Vn, Vnm1;           // fine-level volumes at t_n, t_{n−1}
  std::vector<std::array<std::vector<real>, 3>> dV;  // face swept volumes t_{n−1} → t_n
  std::vector<std::vector<Vec3>> nodes;  // moving grid: nodes at t_n per block (else empty)
  std::vector<StepRecord> steps;         // the records of the steps so far
  int periods = 0;                       // complete periods
  bool periodic = false;
  SurfaceHarmonics harmonics;                  // of the last complete period; points: mean wall
  std::vector<real> sum_mean, sum_re, sum_im;  // Fourier sums of the period under way
  std::vector<real> structure;                 // CoupledStructure::save(), empty without one
};

using StepMonitor = std::function<void(const StepRecord&, const UnsteadyParams&)>;
// Called after each physical step with the fine level (snapshots).
using StepHook = std::function<void(const StepRecord&, const Level&)>;
// Called between two physical steps of run() with the record of the last one; returning false
// stops the run there (`stopped`). Used for checkpoints and a clean stop on a signal.
using StepControl = std::function<bool(const StepRecord&)>;

class UnsteadySolver {
 public:
  // `mg` holds the converged steady flow on `base` (the grid at t = 0).
  UnsteadySolver(Multigrid& mg, const Grid& base, const FlowParams& fp, const ReferenceValues& ref,
                 const PrescribedMotion& motion, const UnsteadyParams& up,
                 GridAtTime grid_at = nullptr);
  // The same with the wall moved by a structure that responds to the flow (no prescribed motion).
  UnsteadySolver(Multigrid& mg, const Grid& base, const FlowParams& fp, const ReferenceValues& ref,
                 CoupledStructure& structure, const UnsteadyParams& up);

  real dt() const { return dt_; }
  const UnsteadyParams& params() const { return up_; }  // as the run uses them (dt, max_steps)
  // The grid at the last completed step (the moved grid, or the fixed one with transpiration).
  const Grid& current_grid() const { return wall_->grid(); }
  // Advances one physical step; returns its record (run() keeps the records, step() does not).
  StepRecord step();
  int steps_done() const { return n_; }
  // The records of the steps run() has taken (with those of a restored run).
  const std::vector<StepRecord>& records() const { return res_.steps; }
  // Runs, or after restore_state goes on with, the steps up to the end of the run.
  UnsteadyResult run(const StepMonitor& monitor = nullptr, const StepHook& hook = nullptr,
                     const StepControl& control = nullptr);

  // Checkpoints: the state after the last completed step. restore_state, on a solver constructed
  // as for the run that saved it, also sets the fine-level solution to W^n and, for the moving
  // grid, the fine geometry to the saved nodes (the face volume rates and the transpiration wall
  // are rebuilt by the next step); arrays of the wrong sizes throw std::logic_error.
  UnsteadyState save_state() const;
  void restore_state(const UnsteadyState& s);

 private:
  void start();
  SurfaceMotion wall_at(real t) const;
  void set_time_source(bool bdf2);
  void shift_history();
  void extrapolate_start();

  Multigrid& mg_;
  std::unique_ptr<WallModel> wall_;  // how the wall's motion reaches the flow (wall.method)
  FlowParams fp_;
  ReferenceValues ref_;
  PrescribedMotion motion_;
  UnsteadyParams up_;
  real dt_ = 0;
  int n_ = 0;                                 // completed steps
  std::vector<Field> Wn_, Wnm1_;              // fine-level states at t_n, t_{n−1}
  std::vector<std::vector<real>> Vn_, Vnm1_;  // fine-level volumes at t_n, t_{n−1}
  std::vector<Field> Q_;  // the old-time source being formed (storage swapped with Multigrid's)
  CoupledStructure* structure_ = nullptr;
  // Run state kept across run() calls (checkpoints): records, periods, harmonics and the Fourier
  // sums of the period under way.
  UnsteadyResult res_;
  std::vector<real> sum_mean_, sum_re_, sum_im_;
  bool started_ = false;  // res_.harmonics.points (the mean wall) are set
};

}  // namespace sg
