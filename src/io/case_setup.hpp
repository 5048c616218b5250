// From a case configuration to a grid and solver parameters.
#pragma once
#include "io/config.hpp"
#include "mesh/grid.hpp"

namespace sg {

// Builds (generates or reads) the grid of a case, with boundary conditions and connections, and
// validates its topology. `source` names the grid in error messages.
Grid make_case_grid(const CaseConfig& c, std::string* source = nullptr);

FlowParams make_flow_params(const CaseConfig& c);

// The prescribed motion of an unsteady case: ω = 2 k |q∞| / c.
PrescribedMotion make_motion(const CaseConfig& c, const FlowParams& fp);

// Reference values, with the area defaulting to the slab span for built-in airfoil grids.
ReferenceValues make_reference(const CaseConfig& c);

}  // namespace sg
