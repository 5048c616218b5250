// Cell quality of a grid, as the case summary reports it. Per cell and grid direction d, the
// cell's extent e_d is the vector from the centre of its low d face to that of its high d face
// (face centre: the mean of its four nodes). Directions with one cell (a 2D slab's thickness)
// take no part.
//   aspect ratio  max |e_a| / min |e_b| over the cell's directions;
//   skew          90° minus the smallest angle between two of its e_d (0 for orthogonal cells);
//   volume ratio  the larger over the smaller volume of two cells that share a face in a block;
//   min volume    the smallest cell volume (the solver's, mesh/metrics.hpp).
#pragma once
#include <string>

#include <vector>

#include "mesh/grid.hpp"
#include "mesh/metrics.hpp"

namespace sg {

struct GridQuality {
  struct Worst {
    real value = 0;
    std::string where;  // "block 'name' cell (i, j, k)"
  };
  Worst max_aspect_ratio, max_skew_deg, max_volume_ratio, min_volume;
};

// geo[b]: block b's geometry as the solver has it (its volumes are used, not computed again).
GridQuality grid_quality(const Grid& g, const std::vector<const BlockGeometry*>& geo);
// The same for a grid without its geometry at hand (computed block by block).
GridQuality grid_quality(const Grid& g);

}  // namespace sg
