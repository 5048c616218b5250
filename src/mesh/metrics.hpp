// Cell-centred finite-volume geometry of one block: face area vectors and cell volumes.
// Face area of the bilinear quad (a, b, c, d) is S = ½ (c − a) × (d − b); each face is computed
// once and shared by its two cells, so Σ_faces S = 0 per cell to round-off and a uniform flow is
// preserved on any grid. Volume by the divergence theorem, V = ⅓ Σ_f x̄_f · S_f.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "mesh/grid.hpp"
#include "mesh/layout.hpp"

namespace sg {

struct BlockGeometry {
  Layout lay;
  std::array<std::array<std::vector<real>, 3>, 3> S;  // S[d][component], active d only
  std::vector<real> vol;                              // cell volumes (layout; 0 in ghosts)
  std::vector<Vec3> centre;                           // cell centres (interior cells)
  std::array<bool, 3> active{true, true, true};       // false: one cell between two symmetry planes
  std::array<std::vector<real>, 3> omega;             // moving grid: face volume rates ω = dV/dt
                                                      // swept by each face (empty if static)

  Vec3 face(int d, long f) const { return {S[d][0][f], S[d][1][f], S[d][2][f]}; }
};

// Computes the geometry of block `b` (face arrays for the active directions only). Throws
// InputError naming `source`, the block and the first cell whose volume is not positive.
BlockGeometry compute_geometry(const Block& b, const std::string& source,
                               std::array<bool, 3> active = {true, true, true});
// The layout of block b without its metrics: another rank's block in a distributed run.
BlockGeometry layout_only(const Block& b, std::array<bool, 3> active);

// Area vector of the face normal to d whose lowest node is n0, along +d: ½ (x_c − x_a) × (x_d −
// x_b).
Vec3 face_area(const Block& b, int d, Index3 n0);

// Centre (the mean of the four nodes) of the face normal to d whose lowest node is n0: the face
// centres of the loads and of the grid quality.
Vec3 face_centre(const Block& b, int d, Index3 n0);

// Volume of the hexahedron with nodes x[di + 2 dj + 4 dk], by the same face formula as the cells.
real hex_volume(const Vec3 x[8]);

// Volume swept by every face of block `b` moving to the node positions of `to` (same dimensions),
// positive when a face moves along its area vector S (face arrays of g's layout, active
// directions). Σ over a cell's faces (outward) equals V(to) − V(b) to round-off: the discrete
// geometric conservation law.
std::array<std::vector<real>, 3> swept_volumes(const Block& b, const Block& to,
                                               const BlockGeometry& g);

// Sum of |Σ_faces S| over the cells of a block relative to the mean face area: a closure check.
real max_closure_error(const BlockGeometry& g);

}  // namespace sg
