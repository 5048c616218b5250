// A case as a library object (STYLE.md 17): built from its case file, it holds the grid, the
// multigrid solver and, once the unsteady stage has begun, the dual-time integrator. A caller
// converges the steady flow, moves the wall, advances physical steps and reads the loads, in the
// arrays of the wall's own order (WallMesh). The Python module is a thin client of this class.
//
// The wall is moved by one of: the case's prescribed motion ([motion]), its built-in modal
// structure ([aeroelastic]), or a structure outside the solver (couple()): that one is asked, as
// the built-in one is, at the start of every physical step and after every inner cycle, so that
// flow and structure converge together in the dual-time sub-iterations.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coupling/modal_wall.hpp"
#include "io/case_setup.hpp"
#include "io/config.hpp"
#include "solver/multigrid.hpp"
#include "solver/steady.hpp"
#include "unsteady/unsteady.hpp"

namespace sg::driver {

// A structure outside the solver. Times are in flow units (AeroelasticSetup::scales converts).
struct StructureHooks {
  std::function<void(real t, real dt)> begin_step;  // a new step to t of size dt
  std::function<real()> update;    // after an inner cycle: read the loads, set the wall motion;
                                   // returns the relative change of the structure's state
  std::function<void()> end_step;  // the step is accepted
  std::function<std::vector<real>()> save;  // its state, for checkpoints
  std::function<void(const std::vector<real>&)> restore;
};

class Session {
 public:
  // InputError for a bad case, as `stillgrid run` gives it.
  explicit Session(const std::string& case_path, const std::vector<std::string>& overrides = {});
  explicit Session(CaseConfig c);  // a case already loaded
  ~Session();

  const CaseConfig& config() const { return c_; }
  const Grid& grid() const { return grid_; }
  const FlowParams& flow() const { return fp_; }
  const ReferenceValues& reference() const { return ref_; }
  Multigrid& multigrid() { return *mg_; }
  const Level& fine() const { return mg_->fine(); }

  // The steady stage: multigrid cycles until the case's residual drop or cycle cap (a call after
  // a converged stage returns at once); `monitor` is called after every cycle.
  const SteadyResult& solve_steady(const MonitorFn& monitor = nullptr);
  const SteadyResult& steady() const { return steady_; }
  Forces forces() const { return integrate_forces(mg_->fine(), fp_, ref_); }

  // ---- the wall ---------------------------------------------------------------------------
  const coupling::WallMesh& wall() const { return mesh_; }
  // Per wall face: centre, unit normal into the fluid, Cp (the loads' pressure).
  std::vector<SurfacePoint> surface() const { return wall_surface(mg_->fine(), fp_); }
  // Per wall face: the pressure force −(p − p∞) S and the area |S|, in flow units.
  std::vector<WallFaceLoad> face_loads() const { return wall_face_loads(mg_->fine(), fp_); }
  // Q_i = −Σ_f (p − p∞) S_f·φ_i(f) for shapes given per wall face (flow units).
  std::vector<real> generalised_forces(const std::vector<std::vector<Vec3>>& phi) const;

  // ---- the unsteady stage -----------------------------------------------------------------
  // Moves the wall by `hooks` instead of the case's own motion or structure (before
  // start_unsteady).
  void couple(StructureHooks hooks);
  // The wall motion a coupled structure sets: displacement (grid units) and velocity (flow
  // units) per wall node (wall().nodes()); taken at the next inner cycle, or at the start.
  void set_wall_motion(std::vector<Vec3> displacement, std::vector<Vec3> velocity);
  // Begins the unsteady stage from the present flow. dt in flow units; 0: the case's own (an
  // aeroelastic case: from its flutter parameters; else the period over time.steps_per_period).
  void start_unsteady(real dt = 0);
  bool unsteady_started() const { return bool(us_); }
  UnsteadySolver& unsteady();  // after start_unsteady
  // One physical step with all its inner cycles (the stage begins with the case's own step if it
  // has not); InputError once the case's run is complete.
  StepRecord step();
  real dt() const;
  int steps_done() const;
  const std::vector<StepRecord>& steps() const;  // the records of the steps so far

  // An aeroelastic case: its set-up (modal model, SI scales, step) and the built-in coupling (for
  // the mode shapes at the wall nodes and faces).
  bool aeroelastic() const { return bool(modal_); }
  const AeroelasticSetup& aeroelastic_setup() const;
  const coupling::ModalWall& modal_wall() const;

  // Checkpoints in the format of `stillgrid run` (docs/reliability.md): the fine-level flow, the
  // steady stage and, once begun, the unsteady state with the structure's save().
  void write_checkpoint(const std::string& path) const;
  // Restores one written for this case and grid; InputError naming `path` otherwise. An
  // unsteady one also begins the unsteady stage (as start_unsteady with the case's own step).
  void read_checkpoint(const std::string& path);

 private:
  class ExternalWall;
  CaseConfig c_;
  Grid grid_;
  FlowParams fp_;
  ReferenceValues ref_;
  std::unique_ptr<Multigrid> mg_;
  std::unique_ptr<AeroelasticSetup> ae_;
  std::unique_ptr<coupling::ModalWall> modal_;
  coupling::WallMesh mesh_;
  std::unique_ptr<ExternalWall> external_;
  std::unique_ptr<UnsteadySolver> us_;
  SteadyResult steady_;
};

}  // namespace sg::driver
