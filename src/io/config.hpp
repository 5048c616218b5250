// Case files: TOML parsed once into typed structs per module (STYLE.md §7). Unknown keys, wrong
// types and out-of-range values are errors that name the file and the key.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "solver/forces.hpp"
#include "solver/rk.hpp"
#include "solver/steady.hpp"
#include "unsteady/unsteady.hpp"

namespace sg {

struct BcSpec {      // for grid files without boundary conditions (Plot3D)
  int block = 1;     // 1-based
  std::string face;  // imin … kmax
  std::string type;  // wall | farfield | symmetry
  std::string name;
};

struct GridConfig {
  std::string type = "naca";  // naca (built-in C grid) | wing (built-in C-H grid) | plot3d | cgns
  // built-in airfoil C grid
  std::string airfoil = "0012";
  bool sharp_te = true;
  int ni = 192;    // cells along the C (airfoil and both wake branches)
  int nj = 48;     // cells from the wall to the far field
  int n_wake = 0;  // cells per wake branch; 0: ni/6
  double farfield = 25;
  double wall_spacing = 0;
  double wake_aspect = 30;  // C grid and wing section: wake-cut cells at most 30× longer than high
  double span = 1;
  int smoothing = -1;  // elliptic smoothing sweeps; −1: generator default
  // built-in wing C-H grid (gridgen/wing.hpp; ni, nj, n_wake, farfield, wall_spacing, smoothing
  // and airfoil as above, ni = chord cells + both wake branches)
  double root_chord = 0.5587, tip_chord = 0.3682, semispan = 0.762;  // m
  double sweep_deg = 45;                                             // quarter-chord sweep
  int n_span = 16, n_tip_closure = 4, n_outboard = 8, refinement = 0;
  double span_farfield = 10;  // root chords beyond the tip
  double tip_spacing = 0;     // m, spanwise cell at the tip (WingSpec::tip_spacing); 0 = automatic
  bool span_relax = false;    // spanwise nodes relaxed away from the wing (WingSpec::span_relax)
  // grid files
  std::string file;
  std::vector<BcSpec> bc;
  // Cut into at least this many sub-blocks (mesh/split.hpp): the blocks a distributed run shares
  // among its ranks. Fixed here, the result is the same bits for any number of ranks; 0: as the
  // grid comes, cut further only when a run has more ranks than blocks.
  int sub_blocks = 0;
};

struct FlowConfig {
  double mach = 0.8;
  double alpha_deg = 0;
  double beta_deg = 0;
  double gamma = 1.4;
  int farfield_vortex = -1;  // point-vortex far-field correction: 1 on, 0 off, −1 auto (2D grids)
};

struct MultigridConfig {
  int levels = 1;
  std::string cycle = "W";
  int post_smoothing = 0;  // RK cycles after the prolongation (W(1, post_smoothing))
  int fmg_cycles = 0;      // full-multigrid start: cycles per coarse level (0 = none)
};

struct OutputConfig {
  int monitor_every = 10;
  // Each monitor line of the steady stage also names the cell where the density residual peaks
  // (one residual evaluation per line): where a slow or stalled convergence lives.
  bool residual_peak = false;
  bool cgns = true;
  // A checkpoint (checkpoint.bin) after every this many multigrid cycles: in the steady stage
  // after that cycle, in the unsteady stage after the physical step in which the count is
  // reached; also at the end of each stage and on a clean stop (0: only then).
  int checkpoint_every = 100;
};

struct TimeConfig {
  bool enabled = false;  // a [time] section makes the case unsteady
  UnsteadyParams params;
};

struct MotionConfig {
  double pitch_amp_deg = 0;
  double reduced_frequency = 0;  // k = ωc/(2U∞)
  Vec3 pivot{0.25, 0, 0};
  double plunge_amp = 0;  // chords
  double plunge_phase_deg = 0;
  std::string mode = "none";
  double mode_amp = 0;
  double mode_phase_deg = 0;
};

// [aeroelastic]: the wall moves with a modal structure (DESIGN.md §4); the flutter parameters
// give the free stream in SI units: U∞ = V_f b_s ω_α √μ, ρ∞ = (ρμ)/μ, a∞ = U∞/M.
struct AeroelasticConfig {
  bool enabled = false;
  std::string modes = "plate";       // modal directory (docs/structure.md; "@data/..." is the
                                     // repository's data/), a NASTRAN .f06 or .pch file, or
                                     // "plate": the built-in plate model
  std::string nodes;                 // NASTRAN modes: the GRID points (bulk data or nodes.csv)
  std::array<int, 3> axes{0, 2, 1};  // solver axis d = file axis axes[d] (file: x, span, normal)
  int n_modes = 4;                   // the first n modes of the data
  double mass_ratio = 225.82;        // μ
  double vf = 0.3;                   // speed index V_f
  double b_s = 0.27935;              // reference semichord [m]
  double omega_alpha = 239.3;        // reference frequency [rad/s]
  double rho_mu = 14.315;            // ρ∞ μ [kg/m³]
  double length_unit = 1;            // metres per grid unit
  double zeta = -1;                  // structural damping of every mode; −1: as in the data
  int initial_mode = 1;              // the mode given the initial velocity ...
  double initial_velocity = 1e-3;    // ... ξ' (0) [√kg/s for mass-normalised shapes]
  int steps_per_cycle = 40;          // physical steps per 2π/ω_α
  double duration = 0.25;            // simulated time [s]
  double identify_from = 0.3;        // fraction of the record skipped before identification
  std::string conditions;            // a table of test points (io/conditions.hpp), "@data/..."
  double condition = 0;              // its row (Mach number): sets flow.mach and mass_ratio
  int pulse_mode = 0;                // > 0: that mode is forced through a Gaussian pulse (the
                                     // reduced-order model's runs), the others held at zero
  double pulse_amplitude = 1e-4;     // its peak ξ
  double pulse_width = 0;            // its σ [s]; 0: three time steps
};

struct CaseConfig {
  std::string file;  // the case.toml path
  std::string name;
  GridConfig grid;
  FlowConfig flow;
  DissipationParams dissipation;
  RkParams rk;
  SteadyParams steady;
  MultigridConfig multigrid;
  ReferenceValues reference;
  bool reference_area_given = false;
  OutputConfig output;
  TimeConfig time;
  MotionConfig motion;
  AeroelasticConfig aeroelastic;
  // Every key read, as "section.key" (grid.bc[1].face, ...), with its final value in TOML-like
  // syntax: the fully resolved settings, defaults included.
  std::map<std::string, std::string> resolved;
};

// `path` is a case directory (containing case.toml) or a .toml file. Each override is
// "section.key=value", the value in TOML syntax (a bare word is taken as a string).
CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from TOML text (tests).
CaseConfig parse_case(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides = {});

// The resolved settings a restart must match ("key = value" lines, sorted): all but those that
// only affect output or the length of the run (restart_may_change).
std::string restart_settings(const CaseConfig& c);
// output.*, solver.max_cycles, time.periods, time.max_steps.
bool restart_may_change(const std::string& key);
// What a run that starts from another run's steady stage (`stillgrid run --steady-start`) may
// set otherwise: what a restart may, and the keys that only the unsteady stage reads (time.*,
// motion.*, and of [aeroelastic] vf, zeta, initial_mode, initial_velocity, steps_per_cycle,
// duration, identify_from and pulse_*).
bool steady_start_may_change(const std::string& key);
// The lines of restart_settings text that a steady start must match.
std::string steady_stage_settings(const std::string& restart_settings);

}  // namespace sg
