#include "io/case_setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "gridgen/airfoil.hpp"
#include "gridgen/wing.hpp"
#include "gridio/cgns_io.hpp"
#include "gridio/plot3d.hpp"
#include "io/conditions.hpp"
#include "io/files.hpp"
#include "mesh/layout.hpp"
#include "mesh/split.hpp"
#include "par/comm.hpp"
#include "solver/operator.hpp"
#include "structure/nastran.hpp"
#include "structure/plate.hpp"
#include "structure/rom.hpp"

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

namespace {

gridgen::CGridSpec cgrid_spec(const GridConfig& g) {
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
  return spec;
}

gridgen::WingSpec wing_spec(const GridConfig& g) {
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
  spec.tip_spacing = g.tip_spacing;
  spec.span_relax = g.span_relax;
  spec.wall_spacing = g.wall_spacing;
  spec.wake_aspect = g.wake_aspect;
  if (g.smoothing >= 0) spec.smoothing_iterations = g.smoothing;
  return spec;
}

// The flow solver's bytes per (ghost-padded) fine-level cell for the case's multigrid levels:
// Multigrid::memory_bytes of a box of 4 · 2^(levels − 1) cells per active direction (1 across a
// slab), divided by its padded fine cells. Scaled by a grid's padded cells it gives that grid's
// memory_bytes_per_cell · cells, 3 % (2D) to 7 % (3D) high for large grids: the probe's coarse
// levels carry relatively more ghost layers. Levels past the 6th (2D) or 4th (3D) are left out
// of the probe (they add less than 0.1 %), which keeps it below 40 000 cells.
double bytes_per_padded_cell(const CaseConfig& c, bool slab) {
  CaseConfig probe = c;
  probe.multigrid.levels = std::min(c.multigrid.levels, slab ? 6 : 4);
  const int n = 4 << (probe.multigrid.levels - 1);
  Grid g;
  Block b;
  b.name = "probe";
  b.cells = {n, n, slab ? 1 : n};
  for (int k = 0; k <= b.cells.k; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) b.nodes.push_back({real(i) / n, real(j) / n, real(k) / n});
  g.blocks.push_back(std::move(b));
  for (int s = 0; s < 6; ++s)
    g.patches.push_back({0, whole_face(g.blocks[0], Side(s)),
                         slab && s >= 4 ? BcType::Symmetry : BcType::Farfield, ""});
  const Multigrid mg(g, "memory probe", make_flow_params(c), c.rk, make_multigrid_params(probe));
  return double(mg.memory_bytes()) / double(Layout(g.blocks[0].cells, {true, true, !slab}).size);
}

std::string human_bytes(double bytes) {
  return bytes >= 1e12  ? fmt::format("{:.3g} TB", bytes / 1e12)
         : bytes >= 1e9 ? fmt::format("{:.3g} GB", bytes / 1e9)
                        : fmt::format("{:.3g} MB", bytes / 1e6);
}

}  // namespace

MemoryEstimate estimate_memory(const CaseConfig& c, const std::vector<Index3>& blocks, bool slab) {
  MemoryEstimate m;
  double padded = 0;
  for (const Index3& n : blocks) {
    m.cells += double(n.i) * n.j * n.k;
    // Layout's size, in floating point: the grids this check refuses overflow a long.
    double p = 1;
    for (int d = 0; d < 3; ++d) p *= n[d] + (slab && d == 2 ? 0 : 2 * NG);
    padded += p;
  }
  m.bytes = bytes_per_padded_cell(c, slab) * padded;
  return m;
}

void check_memory(const CaseConfig& c, const std::vector<Index3>& blocks, bool slab) {
  const MemoryEstimate need = estimate_memory(c, blocks, slab);
  const AvailableMemory have = available_memory();
  if (need.bytes <= have.bytes) return;
  std::string dims;
  for (const Index3& n : blocks)
    dims += fmt::format("{}{} x {} x {}", dims.empty() ? "" : " + ", n.i, n.j, n.k);
  input_error(
      "{}: the grid of {} = {:.4g} cells needs about {} ({:.0f} bytes per cell, "
      "memory_bytes_per_cell) but {} is available ({}); make the grid smaller",
      c.file, dims, need.cells, human_bytes(need.bytes), need.bytes / need.cells,
      human_bytes(have.bytes), have.source);
}

namespace {

// The generators name the fields of their spec (WingSpec.n_normal); the user set keys of the
// case file's [grid]: the message again, with the file and the key.
template <class Build>
Grid with_case_keys(const CaseConfig& c, Build&& build) {
  try {
    return build();
  } catch (const InputError& e) {
    static constexpr std::pair<std::string_view, std::string_view> keys[] = {
        {"WingSpec.section", "grid.airfoil"},
        {"WingSpec.n_normal", "grid.nj"},
        {"WingSpec.n_chord", "grid.ni − 2 n_wake"},
        {"WingSpec.sweep_quarter_chord_deg", "grid.sweep_deg"},
        {"WingSpec.smoothing_iterations", "grid.smoothing"},
        {"CGridSpec.n_airfoil", "grid.ni − 2 n_wake"},
        {"CGridSpec.n_normal", "grid.nj"},
        {"CGridSpec.smoothing_iterations", "grid.smoothing"},
        {"WingSpec.", "grid."},
        {"CGridSpec.", "grid."}};
    std::string m = e.what();
    for (const auto& [from, to] : keys)
      if (m.starts_with(from)) {
        m = std::string(to) + m.substr(from.size());
        break;
      }
    input_error("{}: {}", c.file, m);
  }
}

}  // namespace

std::optional<gridgen::WingGridQuality> wing_grid_quality(const CaseConfig& c, const Grid& grid) {
  if (c.grid.type != "wing") return std::nullopt;
  return gridgen::measure_wing_grid(grid.whole ? *grid.whole : grid, wing_spec(c.grid));
}

Grid make_case_grid(const CaseConfig& c, std::string* source) {
  const GridConfig& g = c.grid;
  Grid grid;
  std::string src;
  // Generated grids are checked against the memory available before they are built; a grid
  // file, once read (its nodes are a small part of what the solver needs).
  if (g.type == "naca") {
    const gridgen::CGridSpec spec = cgrid_spec(g);
    check_memory(c, {{g.ni, g.nj, 1}}, true);
    grid = with_case_keys(c, [&] { return gridgen::make_airfoil_cgrid(spec); });
    src = fmt::format("{} (built-in NACA {} C grid)", c.file, g.airfoil);
  } else if (g.type == "wing") {
    const gridgen::WingSpec spec = wing_spec(g);
    const gridgen::WingLayout wl = gridgen::wing_layout(spec);
    check_memory(c, {{wl.ni, wl.nj, wl.nk}}, false);
    grid = with_case_keys(c, [&] { return gridgen::make_wing_grid(spec); });
    src = fmt::format("{} (built-in {} wing C-H grid)", c.file, g.airfoil);
  } else {
    src = g.file;
    grid = g.type == "plot3d" ? read_plot3d(g.file) : read_cgns(g.file);
    std::vector<Index3> cells;
    bool slab = true;
    for (const Block& b : grid.blocks) {
      cells.push_back(b.cells);
      slab = slab && b.cells.k == 1;
    }
    check_memory(c, cells, slab);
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
  // Sub-blocks for the ranks of a distributed run, cut at multiples of the coarsest multigrid
  // level's cell, so that every level keeps the cut.
  const int want = std::max(g.sub_blocks, par::size());
  if (want > int(grid.blocks.size())) {
    const std::size_t before = grid.blocks.size();
    grid = split_into(grid, want, 1 << (c.multigrid.levels - 1));
    if (int(grid.blocks.size()) < want)
      input_error(
          "{}: the grid cannot be cut into {} sub-blocks ({} blocks at most, with every cut at a "
          "multiple of {} cells for {} multigrid levels); expected grid.sub_blocks and the "
          "number of ranks at most {}",
          c.file, want, grid.blocks.size(), 1 << (c.multigrid.levels - 1), c.multigrid.levels,
          grid.blocks.size());
    if (g.sub_blocks < par::size() && par::root())
      fmt::print(stderr,
                 "stillgrid: note: the grid's {} block(s) cut into {} sub-blocks for {} ranks; "
                 "set grid.sub_blocks to fix the cut, so that any number of ranks gives the same "
                 "result\n",
                 before, grid.blocks.size(), par::size());
  }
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

coupling::ModalWall make_modal_wall(const CaseConfig& c, const AeroelasticSetup& ae,
                                    const Grid& grid, const Level& fine) {
  structure::TpsOptions tps;
  tps.plane_axes = {0, 2};  // the planform plane of the solver frame (x, span)
  try {
    coupling::ModalWall wall(ae.model, grid, fine, ae.scales, ae.start, tps);
    if (const AeroelasticConfig& a = c.aeroelastic; a.pulse_mode > 0) {
      // A forced-motion run of the reduced-order model: a Gaussian pulse of one mode.
      structure::GaussianPulse pulse;
      pulse.mode = a.pulse_mode - 1;
      pulse.amplitude = a.pulse_amplitude;
      pulse.sigma = a.pulse_width > 0 ? a.pulse_width : 3 * ae.dt_seconds;
      pulse.t0 = 6 * pulse.sigma;
      pulse.dt = ae.dt_seconds;  // the wall velocity a coupled run would give these ξ
      const int n = a.n_modes;
      wall.set_prescribed([pulse, n](double t) { return pulse.at(t, n); });
    }
    return wall;
  } catch (const InputError& e) {
    input_error(
        "{}: aeroelastic.modes = {} (the spline's source points are its nodes, in the order of "
        "nodes.csv or of the GRID points): {}",
        c.file, c.aeroelastic.modes, e.what());
  }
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
    const bool nastran = structure::is_nastran_modes(a.modes);
    if (nastran && a.nodes.empty())
      input_error(
          "{}: aeroelastic.modes = {} (NASTRAN modes) needs aeroelastic.nodes: the bulk data "
          "file with the GRID cards, or a nodes.csv coordinates table",
          c.file, a.modes);
    if (!nastran && !a.nodes.empty())
      input_error(
          "{}: aeroelastic.nodes = {}: only NASTRAN modes (a .f06 or .pch file) take it; the "
          "modal directory {} has its own nodes.csv",
          c.file, a.nodes, a.modes);
    model = nastran ? structure::read_nastran_modes(resolve_case_path(a.modes, c.file),
                                                    resolve_case_path(a.nodes, c.file))
                    : structure::read_modal(resolve_case_path(a.modes, c.file));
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
