#include "io/case_setup.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/error.hpp"
#include "gridgen/airfoil.hpp"
#include "gridgen/wing.hpp"
#include "gridio/cgns_io.hpp"
#include "gridio/plot3d.hpp"
#include "io/conditions.hpp"
#include "solver/operator.hpp"
#include "structure/plate.hpp"

namespace sg {

namespace {

Side parse_side(const std::string& s) {
  for (int i = 0; i < 6; ++i)
    if (s == side_name(Side(i))) return Side(i);
  throw std::logic_error("bad face name " + s);  // checked by the config reader
}

BcType parse_bc(const std::string& s) {
  if (s == "wall") return BcType::Wall;
  if (s == "farfield") return BcType::Farfield;
  return BcType::Symmetry;
}

}  // namespace

Grid make_case_grid(const CaseConfig& c, std::string* source) {
  const GridConfig& g = c.grid;
  Grid grid;
  std::string src;
  if (g.type == "naca") {
    gridgen::CGridSpec spec;
    spec.airfoil = g.airfoil;
    spec.sharp_te = g.sharp_te;
    spec.n_wake = g.n_wake > 0 ? g.n_wake : g.ni / 6;
    spec.n_airfoil = g.ni - 2 * spec.n_wake;
    spec.n_normal = g.nj;
    spec.farfield = g.farfield;
    spec.wall_spacing = g.wall_spacing;
    spec.wake_aspect = g.wake_aspect;
    spec.span = g.span;
    if (g.smoothing >= 0) spec.smoothing_iterations = g.smoothing;
    grid = gridgen::make_airfoil_cgrid(spec);
    src = fmt::format("{} (built-in NACA {} C grid)", c.file, g.airfoil);
  } else if (g.type == "wing") {
    gridgen::WingSpec spec;
    spec.section = g.airfoil;
    spec.root_chord = g.root_chord;
    spec.tip_chord = g.tip_chord;
    spec.semispan = g.semispan;
    spec.sweep_quarter_chord_deg = g.sweep_deg;
    spec.refinement = g.refinement;
    spec.n_wake = g.n_wake > 0 ? g.n_wake : spec.n_wake;
    spec.n_chord = g.ni - 2 * spec.n_wake;
    spec.n_normal = g.nj;
    spec.n_span = g.n_span;
    spec.n_tip_closure = g.n_tip_closure;
    spec.n_outboard = g.n_outboard;
    spec.farfield = g.farfield;
    spec.span_farfield = g.span_farfield;
    spec.wall_spacing = g.wall_spacing;
    spec.wake_aspect = g.wake_aspect;
    if (g.smoothing >= 0) spec.smoothing_iterations = g.smoothing;
    grid = gridgen::make_wing_grid(spec);
    src = fmt::format("{} (built-in {} wing C-H grid)", c.file, g.airfoil);
  } else {
    src = g.file;
    grid = g.type == "plot3d" ? read_plot3d(g.file) : read_cgns(g.file);
    for (const auto& b : g.bc) {
      if (b.block > int(grid.blocks.size()))
        input_error("{}: grid.bc names block {} but {} has {} blocks", c.file, b.block, g.file,
                    grid.blocks.size());
      const Block& blk = grid.blocks[b.block - 1];
      grid.patches.push_back(
          {b.block - 1, whole_face(blk, parse_side(b.face)), parse_bc(b.type), b.name});
    }
    if (g.type == "plot3d") find_connections(grid);
  }
  validate_topology(grid, src);
  if (source) *source = src;
  return grid;
}

FlowParams make_flow_params(const CaseConfig& c) {
  FlowParams fp;
  fp.gas.gamma = c.flow.gamma;
  fp.inf = freestream(c.flow.mach, c.flow.alpha_deg, c.flow.beta_deg, fp.gas);
  fp.diss = c.dissipation;
  // On by default for the built-in airfoil grids (2D slabs), where it removes most of the lift
  // error of a far field at 20–30 chords.
  fp.vortex.enabled =
      c.flow.farfield_vortex == 1 || (c.flow.farfield_vortex == -1 && c.grid.type == "naca");
  fp.vortex.centre = c.reference.moment_point;
  return fp;
}

PrescribedMotion make_motion(const CaseConfig& c, const FlowParams& fp) {
  const real deg = std::numbers::pi / 180;
  PrescribedMotion m;
  m.omega = 2 * c.motion.reduced_frequency * norm(fp.inf.q) / c.reference.length;
  m.pitch_amp = c.motion.pitch_amp_deg * deg;
  m.pivot = c.motion.pivot;
  m.plunge_amp = c.motion.plunge_amp;
  m.plunge_phase = c.motion.plunge_phase_deg * deg;
  m.mode = c.motion.mode;
  m.mode_amp = c.motion.mode_amp;
  m.mode_phase = c.motion.mode_phase_deg * deg;
  return m;
}

MultigridParams make_multigrid_params(const CaseConfig& c) {
  MultigridParams mp;
  mp.levels = c.multigrid.levels;
  mp.gamma = c.multigrid.cycle == "W" ? 2 : 1;
  mp.post = c.multigrid.post_smoothing;
  return mp;
}

ReferenceValues make_reference(const CaseConfig& c) {
  ReferenceValues r = c.reference;
  if (!c.reference_area_given)
    r.area = c.grid.type == "naca" ? c.grid.span
             : c.grid.type == "wing"
                 ? 0.5 * c.grid.semispan * (c.grid.root_chord + c.grid.tip_chord)
                 : 1.0;
  return r;
}

coupling::FlowScales aeroelastic_scales(const CaseConfig& c) {
  const AeroelasticConfig& a = c.aeroelastic;
  const double speed = a.vf * a.b_s * a.omega_alpha * std::sqrt(a.mass_ratio);
  return {a.length_unit, a.rho_mu / a.mass_ratio, speed / c.flow.mach};
}

AeroelasticSetup make_aeroelastic(const CaseConfig& c) {
  const AeroelasticConfig& a = c.aeroelastic;
  AeroelasticSetup s;
  // The modal data, in the solver frame.
  structure::ModalModel model;
  if (a.modes == "plate") {
    // The built-in plate model of the 445.6 wing, seen at an 11 × 11 grid of the planform.
    structure::Agard445PlateSpec spec;
    spec.n_modes = a.n_modes;
    std::vector<Vec3> nodes;
    const structure::Trapezoid& p = spec.planform;
    for (int j = 0; j <= 10; ++j)
      for (int i = 0; i <= 10; ++i) {
        const double y = p.semispan * j / 10;
        nodes.push_back({p.le_x(y) + p.chord(y) * i / 10, y, 0});
      }
    model = structure::agard445_modal_model(spec, nodes);
  } else {
    model = structure::read_modal(resolve_case_path(a.modes, c.file));
  }
  if (int(model.modes.size()) < a.n_modes)
    input_error("aeroelastic.n_modes = {}: the modal data {} has only {} modes", a.n_modes, a.modes,
                model.modes.size());
  model.modes.resize(a.n_modes);
  if (a.zeta >= 0)
    for (auto& m : model.modes) m.damping = a.zeta;
  s.model = structure::to_frame(model, a.axes);
  // The free stream of the flutter parameters, and the flow's units in SI.
  s.scales = aeroelastic_scales(c);
  s.speed = s.scales.a * c.flow.mach;
  s.dt_seconds = 2 * std::numbers::pi / a.omega_alpha / a.steps_per_cycle;
  s.steps = std::max(1, int(std::lround(a.duration / s.dt_seconds)));
  s.start.xi.assign(a.n_modes, 0.0);
  s.start.xi_dot.assign(a.n_modes, 0.0);
  s.start.xi_dot[a.initial_mode - 1] = a.initial_velocity;
  return s;
}

}  // namespace sg
