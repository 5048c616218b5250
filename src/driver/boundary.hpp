// `stillgrid boundary`: the flutter boundary V_f(M), ω_f/ω_α(M) of an aeroelastic case over every
// row of its conditions table (aeroelastic.conditions), for one wall method or both. Each
// (Mach, method) point is an automatic flutter search (driver/flutter_search.hpp) in its own sweep
// directory, DIR/<method>/M<mach>, two runs at a time on two cores; finished runs and points are
// reused, so a stopped boundary resumes with the same command. DIR/boundary.csv and
// DIR/boundary.json (rewritten after every point), with the experiment and the linear theory
// of the tables, and DIR/boundary.png (scripts/plot_boundary.py).
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "driver/flutter.hpp"
#include "io/conditions.hpp"
#include "io/config.hpp"

namespace sg::driver {

struct BoundaryOptions {
  FlutterOptions flutter;        // case, output, jobs, overrides, rerun, search options, executable
  std::string methods = "both";  // both, or a comma-separated list of wall methods
  std::string machs;             // a subset of the table's Mach numbers, comma-separated
  std::string linear = "@data/agard445_flutter_sdpm_linear_computed.csv";
};

// What a study over a case's conditions table reads (stillgrid boundary, stillgrid rom): the
// case, its table, the linear-theory table (`linear`: a path, or empty for none) and the Mach
// numbers to run (`machs`: a comma-separated subset of the table, or empty for every row).
// InputError naming the case when it has no aeroelastic.conditions (`what` names the study), or
// naming --machs for a Mach number the table lacks.
struct ConditionsStudy {
  CaseConfig c;
  std::vector<FlutterCondition> table, linear;
  std::vector<double> machs;
};
ConditionsStudy read_conditions_study(const std::string& case_path,
                                      const std::vector<std::string>& overrides,
                                      const std::string& linear, const std::string& machs,
                                      const std::string& what);
int run_boundary(const BoundaryOptions& o);

// ---- pure logic --------------------------------------------------------------------------------

// One point of the boundary: a Mach number and a wall method, its result when searched.
struct BoundaryPoint {
  double mach = 0;
  std::string method;
  std::optional<double> vf, freq_ratio, uncertainty;
  std::string result = "pending";  // found, no-bracket, failed, incomplete, pending
  std::string mode, limited_by, message;
  int runs = 0;        // runs used (reused ones included)
  int runs_done = 0;   // runs done for it by this process ...
  double seconds = 0;  // ... and their wall time
};

// The first V_f of a point's search: 0.95 of the measured V_f, else the same method's result at
// the nearest lower Mach number, else 0.95 of the linear theory's, else `fallback`.
double boundary_start(double mach, std::optional<double> measured, std::optional<double> previous,
                      std::optional<double> linear, double fallback);

// Seconds left: the points not done times the mean runs per finished point (6 before any)
// times the mean seconds per run of their method (the other method's, ×2 for the moving grid
// from transpiration, before any of its own), divided by the runs in parallel. nullopt before
// any run was timed.
std::optional<double> boundary_eta(const std::vector<BoundaryPoint>& points, int parallel);

}  // namespace sg::driver
