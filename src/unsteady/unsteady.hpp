// Unsteady flow by dual time stepping (DESIGN.md §3): BDF2 in physical time (BDF1 for the first
// step), every step a steady problem in pseudo time solved by the RK/multigrid machinery, with the
// wall moving either with the grid (the reference method, ALE with the discrete GCL) or through
// the transpiration condition on the grid that never moves (the paper's method).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "motion/prescribed.hpp"
#include "solver/multigrid.hpp"
#include "solver/steady.hpp"

namespace sg {

enum class WallMethod { MovingGrid, Transpiration };

struct UnsteadyParams {
  WallMethod method = WallMethod::MovingGrid;
  int steps_per_period = 32;
  int periods = 3;          // the most periods to run
  real periodic_tol = 0;    // stop once max|CL(t) − CL(t − T)| over a period < tol × CL amplitude
  int inner_cycles = 40;    // cap on pseudo-time cycles per physical step
  real inner_drop = 3;      // stop the inner iterations after this many orders ...
  real force_tol = 1e-6;    // ... or when |ΔCL| and |ΔCM| between inner cycles fall below this
  real alpha_mean_deg = 0;  // the free-stream incidence (for the α(t) history)
};

struct StepRecord {
  int step = 0;
  real time = 0, alpha_deg = 0, plunge = 0;
  Forces forces;
  int inner = 0;
  real inner_drop = 0;
  real seconds = 0;
};

// Fourier sums of the wall Cp over the last complete period: Cp ≈ mean + re sin ωt + im cos ωt,
// "re" in phase with the motion.
struct SurfaceHarmonics {
  std::vector<SurfacePoint> points;  // the mean wall (t = 0): positions, normals, steady Cp
  std::vector<real> mean, re, im;
};

struct UnsteadyResult {
  std::vector<StepRecord> steps;
  int periods = 0;          // periods run
  bool periodic = false;    // the periodicity criterion was met
  SurfaceHarmonics harmonics;
  real seconds = 0;
};

// The grid at time t for the moving-grid method (default: moved_grid of the prescribed motion).
using GridAtTime = std::function<Grid(real t)>;

using StepMonitor = std::function<void(const StepRecord&, const UnsteadyParams&)>;
// Called after each physical step with the fine level (snapshots).
using StepHook = std::function<void(const StepRecord&, const Level&)>;

class UnsteadySolver {
 public:
  // `mg` holds the converged steady flow on `base` (the grid at t = 0).
  UnsteadySolver(Multigrid& mg, const Grid& base, const FlowParams& fp, const ReferenceValues& ref,
                 const PrescribedMotion& motion, const UnsteadyParams& up,
                 GridAtTime grid_at = nullptr);

  real dt() const { return dt_; }
  // The grid at the last completed step (the moved grid, or the fixed one with transpiration).
  const Grid& current_grid() const { return current_; }
  // Advances one physical step; returns its record.
  StepRecord step();
  UnsteadyResult run(const StepMonitor& monitor = nullptr, const StepHook& hook = nullptr);

 private:
  void move_wall(real t, bool bdf2);
  void set_time_source(bool bdf2);
  void shift_history();

  Multigrid& mg_;
  Grid base_, current_;
  FlowParams fp_;
  ReferenceValues ref_;
  PrescribedMotion motion_;
  UnsteadyParams up_;
  real dt_ = 0;
  int n_ = 0;                                         // completed steps
  std::vector<Field> Wn_, Wnm1_;                      // fine-level states at t_n, t_{n−1}
  std::vector<std::vector<real>> Vn_, Vnm1_;          // fine-level volumes at t_n, t_{n−1}
  std::vector<std::array<std::vector<real>, 3>> dV_;  // face swept volumes of the last step
  GridAtTime grid_at_;
};

}  // namespace sg
