// The wall of a grid as a surface mesh: its nodes, each once (wall patches meet at shared edges),
// and the wall faces of the fine level as quadrilaterals of those nodes, in the order of
// wall_surface (the order of the loads and of the per-face wall arrays). A structure that moves
// the wall is asked for the motion of these nodes (SurfaceMotion is evaluated at them) and is
// given the loads on these faces.
#pragma once
#include <array>
#include <unordered_map>
#include <vector>

#include "mesh/grid.hpp"
#include "solver/level.hpp"

namespace sg::coupling {

class WallMesh {
 public:
  WallMesh() = default;
  // `base`: the undeformed grid; `fine`: its fine level (for the faces).
  WallMesh(const Grid& base, const Level& fine);

  const std::vector<Vec3>& nodes() const { return nodes_; }
  // Per wall face, its four nodes (indices into nodes()), counter-clockwise seen from the side
  // the face index directions make right-handed.
  const std::vector<std::array<int, 4>>& quads() const { return quads_; }
  // The index of the wall node at exactly x0; std::logic_error for any other point (a wall motion
  // is only ever asked for at wall nodes).
  int index(Vec3 x0) const;

 private:
  struct Hash {
    std::size_t operator()(const Vec3& v) const;
  };
  struct Equal {
    bool operator()(const Vec3& a, const Vec3& b) const {
      return a.x == b.x && a.y == b.y && a.z == b.z;
    }
  };
  std::vector<Vec3> nodes_;
  std::vector<std::array<int, 4>> quads_;
  std::unordered_map<Vec3, int, Hash, Equal> index_;
};

}  // namespace sg::coupling
