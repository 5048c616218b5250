// The wall's motion at one time level as the flow solver sees it (DESIGN.md §4): the displacement
// d(x0) and the velocity q_b(x0) of every material point x0 of the undeformed wall. Prescribed
// rigid motion, a prescribed displacement field or the modal structure fill it; moved_grid and
// transpiration_wall (wall_motion.hpp) turn it into a grid or into per-face wall arrays.
#pragma once
#include <functional>

#include "motion/prescribed.hpp"

namespace sg {

struct SurfaceMotion {
  std::function<Vec3(Vec3)> displacement;  // d(x0), exactly zero for a wall at rest
  std::function<Vec3(Vec3)> velocity;      // ∂x/∂t at fixed x0
  bool rigid = false;  // d is a rigid-body motion, applied to every node of the grid

  Vec3 position(Vec3 x0) const { return x0 + displacement(x0); }
};

// The prescribed motion frozen at time t.
SurfaceMotion motion_at(const PrescribedMotion& m, real t);

}  // namespace sg
