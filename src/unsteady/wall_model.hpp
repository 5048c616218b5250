// How the motion of the wall reaches the flow, one class per wall method (DESIGN.md §2, §4): the
// grid moves with the wall (ALE with the discrete geometric conservation law), or the grid never
// moves and the wall conditions carry the motion (transpiration, first or second order). The
// dual-time integrator asks the model for the wall at each new time level and never branches on
// the method itself.
#pragma once
#include <functional>
#include <memory>

#include "motion/surface_motion.hpp"
#include "solver/multigrid.hpp"

namespace sg {

// The grid moves with the wall; the paper's first-order transpiration wall (T.7); the same with
// the first-order Taylor term (d·∇) that carries the condition and the loads to the displaced wall
// (T.10, T.11).
enum class WallMethod { MovingGrid, Transpiration, Transpiration2 };

// The name of the method in case files and outputs (wall.method).
inline const char* wall_method_name(WallMethod m) {
  return m == WallMethod::MovingGrid
             ? "moving-grid"
             : (m == WallMethod::Transpiration ? "transpiration" : "transpiration2");
}

// The grid at time t for the moving-grid method (default: moved_grid of the wall's motion).
using GridAtTime = std::function<Grid(real t)>;

struct UnsteadyState;

class WallModel {
 public:
  virtual ~WallModel() = default;
  // Before the first step, with the wall at t = 0.
  virtual void start(Multigrid& mg, const SurfaceMotion& wall) = 0;
  // The wall at the new time level t = t_{n+1} (step dt; BDF2 unless the first step). With a
  // coupled structure it is called again after every inner cycle, always from the state at t_n.
  virtual void move(Multigrid& mg, real t, real dt, const SurfaceMotion& wall, bool bdf2) = 0;
  // Before the inner iterations of a step, once the state they start from is set.
  virtual void begin_iterations(Multigrid&) {}
  // The step is accepted: the wall at t_{n+1} becomes the one at t_n.
  virtual void accept() {}
  // The grid the flow is solved on: the moved grid at the last level set, or the fixed grid.
  virtual const Grid& grid() const = 0;
  // Checkpoints: what the model carries across steps goes into s (s.nodes, s.dV) and comes back
  // from it; `wall` is the wall at t_n = n dt after n > 0 completed steps.
  virtual void save(UnsteadyState& s) const = 0;
  virtual void restore(Multigrid& mg, const UnsteadyState& s, const SurfaceMotion& wall,
                       real dt) = 0;
};

// `base` is the grid at rest; `grid_at`, if set, gives the moving grid's nodes at t instead of
// moved_grid(base, wall) (a prescribed deformation).
std::unique_ptr<WallModel> make_wall_model(WallMethod m, const Grid& base, GridAtTime grid_at);

}  // namespace sg
