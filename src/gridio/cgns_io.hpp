// CGNS (HDF5) grid files: one base, one structured zone per block, BCs with point ranges, 1-to-1
// connectivity and, on output, cell-centred flow fields.
#pragma once
#include <string>
#include <vector>

#include "mesh/grid.hpp"

namespace sg {

// One cell-centred field for write_cgns, named by its SIDS name (Density, VelocityX, VelocityY,
// VelocityZ, Pressure, Mach, CoefPressure, ...): values per block, interior cells, i fastest
// (ni*nj*nk each).
struct CellField {
  std::string name;
  std::vector<std::vector<double>> values;
};

// Writes base "Base" (3D), zones named after the blocks (with their block order as Ordinal),
// GridCoordinates, ZoneBC (BCWallInviscid / BCFarfield / BCSymmetryPlane, vertex PointRange,
// FamilyName = patch name when non-empty, with a Family_t per name), ZoneGridConnectivity 1to1 as
// stored (both sides) and, if fields are given, FlowSolution at CellCenter. Writes `<path>.tmp`
// and renames it: a failure leaves `path` as it was. InputError on failure or on names CGNS
// cannot hold (block and family names: 1-32 characters, no '/', block names unique).
void write_cgns(const std::string& path, const Grid& g, const std::vector<CellField>& fields = {});

// Reads the first base: structured zones in Ordinal order (file order without one), coordinates,
// BCs with point ranges (wall, far-field and symmetry kinds; FamilySpecified resolved through the
// family) and 1-to-1 connectivity; a connection stored on one side only gets its reverse added.
// Patch names are the BC's FamilyName, else the BC node name. Anything else that affects the
// topology (unstructured zones, point lists, other BC types, general connectivity) is an
// InputError naming the file and zone. The result is not validated: call validate_topology.
Grid read_cgns(const std::string& path);

}  // namespace sg
