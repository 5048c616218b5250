#include "driver/session.hpp"

#include <stdexcept>

#include "core/error.hpp"
#include "io/checkpoint.hpp"

namespace sg::driver {

// The wall of a structure outside the solver: the motion is the node arrays last set, the steps
// and inner cycles go to the caller's hooks.
class Session::ExternalWall final : public CoupledStructure {
 public:
  ExternalWall(const coupling::WallMesh& mesh, StructureHooks hooks)
      : mesh_(mesh),
        hooks_(std::move(hooks)),
        d_(mesh.nodes().size(), Vec3{}),
        v_(mesh.nodes().size(), Vec3{}) {}

  void set(std::vector<Vec3> d, std::vector<Vec3> v) {
    const std::size_t n = mesh_.nodes().size();
    if (d.size() != n || v.size() != n)
      input_error(
          "set_wall_motion: {} displacements and {} velocities for a wall of {} nodes; expected "
          "one of each per node",
          d.size(), v.size(), n);
    d_ = std::move(d);
    v_ = std::move(v);
  }

  void begin_step(real t, real dt) override {
    if (hooks_.begin_step) hooks_.begin_step(t, dt);
  }
  SurfaceMotion motion() const override {
    const coupling::WallMesh* mesh = &mesh_;
    return {[mesh, d = d_](Vec3 x0) { return d[mesh->index(x0)]; },
            [mesh, v = v_](Vec3 x0) { return v[mesh->index(x0)]; }, false};
  }
  real update(const Level&, const FlowParams&) override {
    return hooks_.update ? hooks_.update() : 0;
  }
  void end_step() override {
    if (hooks_.end_step) hooks_.end_step();
  }
  std::vector<real> record() const override { return {}; }
  std::vector<std::string> record_names() const override { return {}; }
  std::vector<real> save() const override {
    return hooks_.save ? hooks_.save() : std::vector<real>{};
  }
  void restore(const std::vector<real>& s) override {
    if (hooks_.restore) hooks_.restore(s);
  }

 private:
  const coupling::WallMesh& mesh_;
  StructureHooks hooks_;
  std::vector<Vec3> d_, v_;
};

Session::Session(const std::string& case_path, const std::vector<std::string>& overrides)
    : Session(load_case(case_path, overrides)) {}

Session::Session(CaseConfig c) : c_(std::move(c)) {
  std::string source;
  grid_ = make_case_grid(c_, &source);
  fp_ = make_flow_params(c_);
  ref_ = make_reference(c_);
  mg_ = std::make_unique<Multigrid>(grid_, source, fp_, c_.rk, make_multigrid_params(c_));
  mg_->set_reference(ref_);
  mesh_ = coupling::WallMesh(grid_, mg_->fine());
  if (c_.aeroelastic.enabled) {
    ae_ = std::make_unique<AeroelasticSetup>(make_aeroelastic(c_));
    modal_ = std::make_unique<coupling::ModalWall>(make_modal_wall(c_, *ae_, grid_, mg_->fine()));
  }
}

Session::~Session() = default;

const SteadyResult& Session::solve_steady(const MonitorFn& monitor) {
  if (us_) input_error("solve_steady: the unsteady stage has begun");
  run_steady(
      steady_, mg_->fine(), fp_, ref_, c_.steady, [this] { return mg_->cycle(); }, monitor);
  return steady_;
}

std::vector<real> Session::generalised_forces(const std::vector<std::vector<Vec3>>& phi) const {
  const std::size_t n = mesh_.quads().size();
  for (std::size_t i = 0; i < phi.size(); ++i)
    if (phi[i].size() != n)
      input_error("generalised_forces: shape {} has {} vectors for a wall of {} faces", i + 1,
                  phi[i].size(), n);
  return sg::generalised_forces(mg_->fine(), fp_, phi);
}

void Session::couple(StructureHooks hooks) {
  if (us_) input_error("couple: the unsteady stage has begun; couple a structure before it");
  external_ = std::make_unique<ExternalWall>(mesh_, std::move(hooks));
}

void Session::set_wall_motion(std::vector<Vec3> displacement, std::vector<Vec3> velocity) {
  if (!external_)
    input_error(
        "set_wall_motion: no structure is coupled (couple() first); the case's own motion moves "
        "the wall otherwise");
  external_->set(std::move(displacement), std::move(velocity));
}

void Session::start_unsteady(real dt) {
  if (us_) input_error("start_unsteady: the unsteady stage has begun already");
  if (!c_.time.enabled)
    input_error("{}: an unsteady run needs a [time] section (inner iterations)", c_.file);
  UnsteadyParams up = c_.time.params;
  if (ae_) {
    up.dt = ae_->dt();
    up.max_steps = ae_->steps;
  }
  if (dt > 0) up.dt = dt;
  if (external_)
    us_ = std::make_unique<UnsteadySolver>(*mg_, grid_, fp_, ref_, *external_, up);
  else if (modal_)
    us_ = std::make_unique<UnsteadySolver>(*mg_, grid_, fp_, ref_, *modal_, up);
  else
    us_ = std::make_unique<UnsteadySolver>(*mg_, grid_, fp_, ref_, make_motion(c_, fp_), up);
}

UnsteadySolver& Session::unsteady() {
  if (!us_) input_error("the unsteady stage has not begun (start_unsteady)");
  return *us_;
}

StepRecord Session::step() {
  if (!us_) start_unsteady();
  // One step of run(), so that the records, the elapsed time and (a forced motion) the harmonics
  // are kept as in `stillgrid run`: its control stops it before a second step.
  const int before = us_->steps_done();
  us_->run(nullptr, nullptr, [](const StepRecord&) { return false; });
  if (us_->steps_done() == before)
    input_error(
        "step: the run of {} is complete after {} physical steps (time.periods, or "
        "aeroelastic.duration)",
        c_.file, before);
  return us_->records().back();
}

real Session::dt() const {
  if (!us_) input_error("dt: the unsteady stage has not begun");
  return us_->dt();
}

int Session::steps_done() const {
  return us_ ? us_->steps_done() : 0;
}

const std::vector<StepRecord>& Session::steps() const {
  static const std::vector<StepRecord> none;
  return us_ ? us_->records() : none;
}

const AeroelasticSetup& Session::aeroelastic_setup() const {
  if (!ae_) input_error("{}: not an aeroelastic case (no [aeroelastic] section)", c_.file);
  return *ae_;
}

const coupling::ModalWall& Session::modal_wall() const {
  if (!modal_) input_error("{}: not an aeroelastic case (no [aeroelastic] section)", c_.file);
  return *modal_;
}

void Session::write_checkpoint(const std::string& path) const {
  sg::write_checkpoint(path, make_checkpoint(restart_settings(c_), grid_fingerprint(grid_), *mg_,
                                             steady_, us_.get()));
}

void Session::read_checkpoint(const std::string& path) {
  if (us_) input_error("read_checkpoint: the unsteady stage has begun; use a new session");
  const Checkpoint ck = sg::read_checkpoint(path);
  check_checkpoint(ck, path, restart_settings(c_), grid_fingerprint(grid_), mg_->fine());
  restore_flow(ck, *mg_);
  steady_ = ck.steady;
  if (ck.unsteady) {
    start_unsteady();
    us_->restore_state(ck.state);
  }
}

}  // namespace sg::driver
