// From a case configuration to a grid and solver parameters.
#pragma once
#include <optional>

#include "coupling/modal_wall.hpp"
#include "gridgen/wing.hpp"
#include "io/config.hpp"
#include "mesh/grid.hpp"
#include "solver/multigrid.hpp"

namespace sg {

// Builds (generates or reads) the grid of a case, with boundary conditions and connections, and
// validates its topology. `source` names the grid in error messages. A grid whose flow solver
// would need more memory than is available is refused first (check_memory): a generated one
// before it is built, a grid file once read.
Grid make_case_grid(const CaseConfig& c, std::string* source = nullptr);

// The built-in wing grid's own quality figures (gridgen::measure_wing_grid) of a case's grid
// (of the uncut grid when it was cut into sub-blocks); nothing for other grid types.
std::optional<gridgen::WingGridQuality> wing_grid_quality(const CaseConfig& c, const Grid& grid);

// The memory the flow solver (Multigrid::memory_bytes, the `memory_bytes_per_cell` of
// summary.json times the cells) needs for blocks of these cells with the case's multigrid
// levels; `slab`: one-cell 2D slabs. Estimated without allocating the grid (a few percent high).
struct MemoryEstimate {
  double cells = 0;
  double bytes = 0;
};
MemoryEstimate estimate_memory(const CaseConfig& c, const std::vector<Index3>& blocks, bool slab);
// InputError, one line naming the case, the grid size, the memory needed and the memory
// available (available_memory), when the estimate exceeds what is available.
void check_memory(const CaseConfig& c, const std::vector<Index3>& blocks, bool slab);

FlowParams make_flow_params(const CaseConfig& c);

// The prescribed motion of an unsteady case: ω = 2 k |q∞| / c.
PrescribedMotion make_motion(const CaseConfig& c, const FlowParams& fp);

// Reference values, with the area defaulting to the slab span for built-in airfoil grids.
ReferenceValues make_reference(const CaseConfig& c);

// The [multigrid] settings as the solver takes them.
MultigridParams make_multigrid_params(const CaseConfig& c);

// What an aeroelastic case needs besides the flow: the modal model in the solver frame, the SI
// values of the flow's units, the physical step and the number of steps, the initial state.
struct AeroelasticSetup {
  structure::ModalModel model;
  coupling::FlowScales scales;
  double speed = 0;       // U∞ [m/s]
  double dt_seconds = 0;  // physical step [s]
  int steps = 0;
  structure::ModalState start;
  double dt() const { return dt_seconds / scales.time(); }  // in flow units
};
AeroelasticSetup make_aeroelastic(const CaseConfig& c);
// The built-in coupling of an aeroelastic case: its modal model splined to the wall of `grid`
// (`fine` its level), in the planform plane of the solver frame. InputError naming the case file
// and aeroelastic.modes when the spline cannot be built.
coupling::ModalWall make_modal_wall(const CaseConfig& c, const AeroelasticSetup& ae,
                                    const Grid& grid, const Level& fine);
// The SI values of the flow's units of an aeroelastic case (part of make_aeroelastic, without
// reading the modal data).
coupling::FlowScales aeroelastic_scales(const CaseConfig& c);

}  // namespace sg
