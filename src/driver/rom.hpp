// `stillgrid rom`: the reduced-order flutter boundary (structure/rom.hpp). Per Mach number of the
// case's conditions table, one forced-motion run per mode on the grid that never moves (a
// Gaussian pulse of that mode, `aeroelastic.pulse_mode`), then the GAF identified from their
// loads, fitted as a rational function of k, coupled with the modal equations, and the flutter
// point found from the eigenvalues over the V_f range. Writes DIR/M<mach>/root_locus.csv,
// DIR/M<mach>/rom.json, DIR/boundary.csv and DIR/boundary.json (method "reduced-order", the
// format of `stillgrid boundary`), and DIR/boundary.png. Finished pulse runs are reused.
#pragma once
#include <string>
#include <vector>

namespace sg::driver {

struct RomOptions {
  std::string case_path;
  std::string machs;  // a subset of the table, comma-separated; default all
  std::string output;
  std::vector<std::string> overrides;
  std::vector<double> vf_range{0.1, 1.0};  // the V_f range of the root locus and the search
  double amplitude = 1e-4;                 // the pulse's peak ξ
  double duration = 0.15;                  // s, each pulse run
  int lags = 8;                            // lag roots of the rational-function fit
  bool continuous = false;                 // the modal equations in continuous time
  bool rerun = false;
  int jobs = 1;          // pulse runs at a time (each in a child process when more than one)
  std::string launcher;  // each pulse run started as `<launcher> stillgrid run ...` (mpirun -np 4)
  std::string executable;  // the stillgrid of those runs (default: this process's executable)
  std::string linear = "@data/agard445_flutter_sdpm_linear_computed.csv";
  std::string compare;  // a `stillgrid boundary` directory whose points are put beside
};

// The case overrides of a pulse run at Mach number `mach`: the user's, the row, the transpiration
// wall, the duration and amplitude, the inner-iteration tolerance; with mode > 0 (1-based) the
// pulsed mode.
std::vector<std::string> pulse_run_sets(const RomOptions& o, double mach, int mode = 0);
int run_rom(const RomOptions& o);

}  // namespace sg::driver
