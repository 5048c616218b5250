#include "coupling/wall_mesh.hpp"

#include <bit>
#include <stdexcept>

namespace sg::coupling {

std::size_t WallMesh::Hash::operator()(const Vec3& v) const {
  const auto h = [](double x) {
    return std::hash<std::uint64_t>{}(std::bit_cast<std::uint64_t>(x));
  };
  return h(v.x) ^ (h(v.y) * 0x9e3779b97f4a7c15ULL) ^ (h(v.z) * 0xc2b2ae3d27d4eb4fULL);
}

WallMesh::WallMesh(const Grid& base, const Level& fine) {
  const auto add = [this](Vec3 x) {
    const auto [it, fresh] = index_.try_emplace(x, int(nodes_.size()));
    if (fresh) nodes_.push_back(x);
    return it->second;
  };
  for (const auto& p : base.patches) {
    if (p.type != BcType::Wall) continue;
    const Block& b = base.blocks[p.block];
    for (int k = p.range.begin.k; k <= p.range.end.k; ++k)
      for (int j = p.range.begin.j; j <= p.range.end.j; ++j)
        for (int i = p.range.begin.i; i <= p.range.end.i; ++i) add(b.node(i, j, k));
  }
  // The faces as update_face_centres walks them: the interior cell's node corner, moved to the
  // far side on a high face, then the four corners along the two tangential directions.
  for (const auto& bf : fine.boundaries) {
    if (bf.type != BcType::Wall) continue;
    const FaceView& v = bf.view;
    const Block& blk = base.blocks[v.block];
    const Layout& L = fine.blocks[v.block].lay();
    const int d = side_dir(v.side), t1 = (d + 1) % 3, t2 = (d + 2) % 3;
    for (int m = 0; m < v.nm; ++m)
      for (int l = 0; l < v.nl; ++l) {
        Index3 n0 = L.cell(v.cell(l, m));
        if (side_high(v.side)) n0[d] += 1;
        std::array<int, 4> q{};
        constexpr int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int c = 0; c < 4; ++c) {
          Index3 n = n0;
          n[t1] += corner[c][0];
          n[t2] += corner[c][1];
          q[c] = index(blk.node(n.i, n.j, n.k));
        }
        quads_.push_back(q);
      }
  }
}

int WallMesh::index(Vec3 x0) const {
  const auto it = index_.find(x0);
  if (it == index_.end())
    throw std::logic_error("WallMesh: a wall motion was asked for a point that is not a wall node");
  return it->second;
}

}  // namespace sg::coupling
