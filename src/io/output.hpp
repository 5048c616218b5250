// Result files of a steady run: summary.json, history.csv, surface.csv, solution.cgns.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "io/config.hpp"
#include "mesh/grid.hpp"
#include "solver/steady.hpp"

namespace sg {

void write_history_csv(const std::string& path, const std::vector<CycleRecord>& h);
void write_surface_csv(const std::string& path, const std::vector<SurfacePoint>& s);
// Grid plus cell-centred Density, VelocityX/Y/Z, Pressure, Mach, CoefPressure.
void write_solution_cgns(const std::string& path, const Grid& g, const Level& fine,
                         const FlowParams& fp);
void write_json(const std::string& path, const nlohmann::json& j);

}  // namespace sg
