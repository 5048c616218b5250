// Flutter test conditions: a table with one row per Mach number, giving the free-stream density
// and the mass ratio μ of that test point (and, where measured, the flutter point). The AGARD
// 445.6 experiment table in data/ is such a table; `aeroelastic.condition = M` in a case picks
// its row (flow.mach and aeroelastic.mass_ratio from the table), and `stillgrid boundary` runs
// every row.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace sg {

struct FlutterCondition {
  double mach = 0;
  double mass_ratio = 0;                 // μ
  std::optional<double> density;         // ρ∞ [kg/m³]
  std::optional<double> vf, freq_ratio;  // the measured flutter point, where the table has it
};

// A CSV file: lines starting with '#' are comments, the first other line is the header. Columns
// read: `mach`, `mass_ratio` (required if need_mu), `rho_kg_m3…` (density), `vf` and
// `freq_ratio…` (a name may carry a suffix such as "(derived)"); an empty cell is absent. Rows
// sorted by Mach number. InputError naming the file (and line) on a missing file or column, or a
// cell that is not a number.
std::vector<FlutterCondition> read_flutter_conditions(const std::string& path, bool need_mu = true);

// The row with this Mach number (within 5e-4); InputError listing the table's Mach numbers
// otherwise. `what` names the key in the message.
const FlutterCondition& find_condition(const std::vector<FlutterCondition>& table, double mach,
                                       const std::string& path, const std::string& what);

// A data path of a case: "@data/…" is the repository's data/, a relative path is relative to
// the case file's folder.
std::string resolve_case_path(const std::string& path, const std::string& case_file);

}  // namespace sg
