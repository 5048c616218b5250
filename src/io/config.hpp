// Case files: TOML parsed once into typed structs per module (STYLE.md §7). Unknown keys, wrong
// types and out-of-range values are errors that name the file and the key.
#pragma once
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
  std::string type = "naca";  // naca (built-in C grid) | plot3d | cgns
  // built-in airfoil C grid
  std::string airfoil = "0012";
  bool sharp_te = true;
  int ni = 192;    // cells along the C (airfoil and both wake branches)
  int nj = 48;     // cells from the wall to the far field
  int n_wake = 0;  // cells per wake branch; 0: ni/6
  double farfield = 25;
  double wall_spacing = 0;
  double span = 1;
  int smoothing = -1;  // elliptic smoothing sweeps; −1: generator default
  // grid files
  std::string file;
  std::vector<BcSpec> bc;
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
};

struct OutputConfig {
  int monitor_every = 10;
  bool cgns = true;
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
};

// `path` is a case directory (containing case.toml) or a .toml file. Each override is
// "section.key=value", the value in TOML syntax (a bare word is taken as a string).
CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from TOML text (tests).
CaseConfig parse_case(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides = {});

}  // namespace sg
