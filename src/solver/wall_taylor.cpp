#include "solver/wall_taylor.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace sg {

bc::WallPrimitive wall_taylor(const FlowBlock& b, const FaceView& v, int l, int m, Vec3 d,
                              const Gas& gas) {
  const Layout& L = b.lay();
  const Index3 c0 = L.cell(v.interior(l, m, 1));
  auto at = [&](Index3 c, int a, int s) {
    c[a] += s;
    return c;
  };
  auto x = [&](Index3 c) { return b.geo.centre[b.interior_index(c.i, c.j, c.k)]; };
  auto phi = [&](Index3 c) { return bc::wall_primitive(b.W.at(L.idx(c)), gas); };
  const Vec3 x0 = x(c0);
  const bc::WallPrimitive p0 = phi(c0);
  Vec3 e[3];                  // position differences along the three grid directions
  bc::WallPrimitive dp[3]{};  // and the (limited) differences of φ
  int missing = -1;           // a direction without neighbours (the span of a 2D slab)
  const int dn = side_dir(v.side);
  for (int a = 0; a < 3; ++a) {
    if (a == dn) {
      // Off the wall: the one-sided difference between the first two cells, limited against the
      // next one.
      const int s = side_high(v.side) ? -1 : 1;
      const Index3 c1 = at(c0, a, s), c2 = at(c0, a, 2 * s);
      SG_ASSERT(L.n[a] >= 2);
      e[a] = x(c1) - x0;
      dp[a] = phi(c1) - p0;
      if (L.n[a] >= 3)
        dp[a] = bc::limited_difference(dp[a], norm(e[a]), phi(c2) - phi(c1), norm(x(c2) - x(c1)),
                                       norm(e[a]));
      continue;
    }
    const bool lo = b.geo.active[a] && c0[a] > 0, hi = b.geo.active[a] && c0[a] + 1 < L.n[a];
    if (lo && hi) {
      const Index3 cm = at(c0, a, -1), cp = at(c0, a, 1);
      const Vec3 xm = x(cm), xp = x(cp);
      e[a] = 0.5 * (xp - xm);
      dp[a] = bc::limited_difference(phi(cp) - p0, norm(xp - x0), p0 - phi(cm), norm(x0 - xm),
                                     norm(e[a]));
    } else if (hi) {
      const Index3 cp = at(c0, a, 1);
      e[a] = x(cp) - x0;
      dp[a] = phi(cp) - p0;
    } else if (lo) {
      const Index3 cm = at(c0, a, -1);
      e[a] = x0 - x(cm);
      dp[a] = p0 - phi(cm);
    } else {
      SG_ASSERT(missing < 0);
      missing = a;
    }
  }
  // No variation across a direction without neighbours: any direction out of the plane of the
  // other two, with a zero difference.
  if (missing >= 0) e[missing] = cross(e[(missing + 1) % 3], e[(missing + 2) % 3]);
  Vec3 w = bc::directional_weights(e[0], e[1], e[2], d);
  // The extrapolation reaches at most one cell along each grid line: beyond that the condition
  // is an extrapolation with a gain above one and the pseudo-time iteration diverges
  // (docs/theory.md §7b).
  for (int a = 0; a < 3; ++a) w[a] = std::clamp(w[a], real(-1), real(1));
  bc::WallPrimitive r;
  for (int a = 0; a < 3; ++a) {
    r.q += w[a] * dp[a].q;
    r.p += w[a] * dp[a].p;
  }
  return r;
}

void set_wall_displacement(Level& lv, const std::vector<std::vector<Vec3>>& disp,
                           const std::vector<std::vector<Vec3>>& displaced_area) {
  SG_ASSERT(disp.size() == lv.boundaries.size() && displaced_area.size() == disp.size());
  for (std::size_t p = 0; p < lv.boundaries.size(); ++p) {
    const BoundaryFaces& bf = lv.boundaries[p];
    BoundaryMotion& mo = lv.motion[p];
    const auto n = std::size_t(bf.view.count());
    SG_ASSERT(disp[p].empty() || (bf.type == BcType::Wall && disp[p].size() == n &&
                                  displaced_area[p].size() == n && mo.normal.size() == n));
    mo.disp = disp[p];
    mo.displaced_area.clear();
    for (const Vec3& S : displaced_area[p]) mo.displaced_area.push_back(norm(S));
  }
}

}  // namespace sg
