#include "io/conditions.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace sg {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r");
    const auto b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::vector<FlutterCondition> read_flutter_conditions(const std::string& path, bool need_mu) {
  std::ifstream in(path);
  if (!in) input_error("{}: cannot read the flutter conditions table", path);
  std::vector<std::string> header;
  std::vector<FlutterCondition> rows;
  int col_mach = -1, col_mu = -1, col_rho = -1, col_vf = -1, col_fr = -1;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    const std::vector<std::string> cells = split_csv(line);
    if (header.empty()) {
      header = cells;
      for (int k = 0; k < int(header.size()); ++k) {
        const std::string& h = header[k];
        if (h == "mach") col_mach = k;
        if (h == "mass_ratio") col_mu = k;
        if (h.rfind("rho_kg_m3", 0) == 0) col_rho = k;
        if (h == "vf" || h.rfind("vf(", 0) == 0) col_vf = k;
        if (h.rfind("freq_ratio", 0) == 0) col_fr = k;
      }
      if (col_mach < 0 || (need_mu && col_mu < 0))
        input_error("{}: line {}: the header needs the columns 'mach'{}", path, n,
                    need_mu ? " and 'mass_ratio'" : "");
      continue;
    }
    auto number = [&](int col, bool required) -> std::optional<double> {
      const std::string cell = col >= 0 && col < int(cells.size()) ? cells[col] : std::string();
      if (cell.empty()) {
        if (required)
          input_error("{}: line {}: column '{}' is empty; expected a number", path, n, header[col]);
        return std::nullopt;
      }
      double v = 0;
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (ec != std::errc() || end != cell.data() + cell.size() || !std::isfinite(v))
        input_error("{}: line {}: column '{}' = '{}' is not a number", path, n, header[col], cell);
      return v;
    };
    FlutterCondition c;
    c.mach = *number(col_mach, true);
    c.mass_ratio = col_mu >= 0 ? *number(col_mu, true) : 0;
    if (c.mach <= 0 || (need_mu && c.mass_ratio <= 0))
      input_error("{}: line {}: mach and mass_ratio must be positive", path, n);
    c.density = number(col_rho, false);
    c.vf = number(col_vf, false);
    c.freq_ratio = number(col_fr, false);
    rows.push_back(c);
  }
  if (rows.empty()) input_error("{}: no flutter conditions (no data rows)", path);
  std::sort(rows.begin(), rows.end(),
            [](const FlutterCondition& a, const FlutterCondition& b) { return a.mach < b.mach; });
  return rows;
}

const FlutterCondition& find_condition(const std::vector<FlutterCondition>& table, double mach,
                                       const std::string& path, const std::string& what) {
  for (const auto& c : table)
    if (std::abs(c.mach - mach) <= 5e-4) return c;
  std::string list;
  for (const auto& c : table) list += fmt::format("{}{}", list.empty() ? "" : ", ", c.mach);
  input_error("{} = {}: {} has no row with this Mach number; expected one of {}", what, mach, path,
              list);
}

std::string resolve_case_path(const std::string& path, const std::string& case_file) {
  const std::string tag = "@data/";
  if (path.rfind(tag, 0) == 0)
    return std::string(STILLGRID_DATA_DIR) + "/" + path.substr(tag.size());
  if (std::filesystem::path(path).is_absolute() || case_file.empty()) return path;
  return (std::filesystem::path(case_file).parent_path() / path).string();
}

}  // namespace sg
