// What the flow solver sees of a moving wall (DESIGN.md §4): for the moving-grid method the moved
// grid; for the transpiration method, per wall face of the undeformed grid, the area vector of the
// displaced face and the body velocity along its normal.
#pragma once
#include <vector>

#include "mesh/grid.hpp"
#include "motion/surface_motion.hpp"

namespace sg {

// The grid at time t. Rigid motion moves every node rigidly (far field included). A deforming
// wall is blended into the volume along the j lines that start on a jmin wall or cut:
// x = x0 + w(s) d_foot, w(s) = 1 − 3s² + 2s³ of the arc-length fraction s along the line, so the
// far field stays fixed; feet on a cut take the displacement of the nearest wall foot along i,
// faded out the same way towards the end of the cut (both sides of a cut move alike); nodes on a
// symmetry plane keep only their displacement within it.
Grid moved_grid(const Grid& base, const SurfaceMotion& m);
inline Grid moved_grid(const Grid& base, const PrescribedMotion& m, real t) {
  return moved_grid(base, motion_at(m, t));
}

struct WallArrays {
  std::vector<std::vector<Vec3>> area;    // per patch (grid order): displaced S' per face, or empty
  std::vector<std::vector<real>> vbn;     // q_b · n (n the inward unit normal of S')
  std::vector<std::vector<Vec3>> centre;  // displaced face centres (loads and moments)
  std::vector<std::vector<Vec3>> disp;    // second-order wall: face-centre displacement d − d_TE
  std::vector<std::vector<Vec3>> mean_centre;  // second-order wall: face centres of the mean wall
};

// Transpiration data at time t for every Wall patch: S' from the displaced face nodes (the same
// face formula as the grid's metrics, so zero motion gives the grid's own S bit for bit), and the
// velocity of the material face centre along the displaced inward normal, and for the
// second-order wall the displacement of the face centre (the mean of its four nodes') less that
// of the trailing edge at the same span station (the mean of the nodes at the two ends of the
// wall's i range, the C-grid convention; docs/theory.md §7b).
WallArrays transpiration_wall(const Grid& base, const SurfaceMotion& m);

inline WallArrays transpiration_wall(const Grid& base, const PrescribedMotion& m, real t) {
  return transpiration_wall(base, motion_at(m, t));
}

}  // namespace sg
