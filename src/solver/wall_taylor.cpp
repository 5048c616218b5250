#include "solver/wall_taylor.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace sg {

Vec3 wall_taylor(const FlowBlock& b, const FaceView& v, int l, int m, Vec3 d) {
  // The differences along the wall span at least kSpan |d| (T.13): the gain of the transfer on
  // the shortest wave the stencil sees stays at 1/kSpan. With kSpan = 1 CT5 at 96 × 24 stalls at
  // 40 inner cycles from α ≈ 1° on; with 2 it converges in 12–24 (docs/theory.md §7b).
  constexpr real kSpan = 2;
  const Layout& L = b.lay();
  const int dn = side_dir(v.side);
  const Index3 c0 = L.cell(v.interior(l, m, 1));
  auto at = [&](Index3 c, int a, int s) {
    c[a] += s;
    return c;
  };
  auto x = [&](Index3 c) { return b.geo.centre[b.interior_index(c.i, c.j, c.k)]; };
  auto phi = [&](Index3 c) { return bc::wall_primitive(b.W.at(L.idx(c))); };
  const Vec3 S0 = b.geo.face(dn, v.face(l, m));
  const Vec3 n0 = (v.sign / norm(S0)) * S0;  // inward unit normal of the mean wall
  const Vec3 x0 = x(c0);
  const bc::WallPrimitive p0 = phi(c0);
  // Along each wall direction the limited difference of φ over ±k cells, k the fewest cells
  // that span kSpan |d|; off the wall the unit normal with a zero difference, so that the
  // weights below take derivatives along the wall only.
  Vec3 e[3];
  bc::WallPrimitive dp[3]{};
  int missing = -1;  // a direction without neighbours (the span of a 2D slab)
  for (int a = 0; a < 3; ++a) {
    if (a == dn) {
      e[a] = n0;
      continue;
    }
    const int nlo = b.geo.active[a] ? c0[a] : 0, nhi = b.geo.active[a] ? L.n[a] - 1 - c0[a] : 0;
    if (nlo > 0 && nhi > 0) {
      const real h = 0.5 * norm(x(at(c0, a, 1)) - x(at(c0, a, -1)));
      const int want = std::max(1, int(std::ceil(kSpan * norm(d) / h)));
      const int k = std::min({want, nlo, nhi});
      const Index3 cm = at(c0, a, -k), cp = at(c0, a, k);
      const Vec3 xm = x(cm), xp = x(cp);
      e[a] = 0.5 * (xp - xm);
      dp[a] = bc::limited_difference(phi(cp) - p0, norm(xp - x0), p0 - phi(cm), norm(x0 - xm),
                                     norm(e[a]));
    } else if (nlo > 0 || nhi > 0) {
      const int s = nhi > 0 ? 1 : -1;
      const Index3 c1 = at(c0, a, s);
      e[a] = real(s) * (x(c1) - x0);
      dp[a] = s > 0 ? phi(c1) - p0 : p0 - phi(c1);
    } else {
      SG_ASSERT(missing < 0);
      missing = a;
    }
  }
  if (missing >= 0) e[missing] = cross(e[(missing + 1) % 3], e[(missing + 2) % 3]);
  auto weights = [&](Vec3 t) { return bc::directional_weights(e[0], e[1], e[2], t); };
  // d = d_n n0 + d_t. The tangential part by the differences along the wall,
  const real d_n = dot(d, n0);
  const Vec3 w = weights(d - d_n * n0);
  Vec3 dq{};
  for (int a = 0; a < 3; ++a) dq += w[a] * dp[a].q;
  // the normal part by continuity at the wall, where q·n0 = O(|d|) (T.12):
  // ∂(q·n0)/∂n = −∇_s·(ρq)/ρ.
  const Vec3 wx = weights({1, 0, 0}), wy = weights({0, 1, 0}), wz = weights({0, 0, 1});
  real div = 0;
  for (int a = 0; a < 3; ++a) div += wx[a] * dp[a].m.x + wy[a] * dp[a].m.y + wz[a] * dp[a].m.z;
  return dq + (-d_n * div / b.W.at(L.idx(c0)).density()) * n0;
}

void set_wall_displacement(Level& lv, const std::vector<std::vector<Vec3>>& disp,
                           const std::vector<std::vector<Vec3>>& mean_centre) {
  SG_ASSERT(disp.size() == lv.boundaries.size() && mean_centre.size() == disp.size());
  for (std::size_t p = 0; p < lv.boundaries.size(); ++p) {
    const BoundaryFaces& bf = lv.boundaries[p];
    BoundaryMotion& mo = lv.motion[p];
    const auto n = std::size_t(bf.view.count());
    SG_ASSERT(disp[p].empty() || (bf.type == BcType::Wall && disp[p].size() == n &&
                                  mean_centre[p].size() == n && mo.normal.size() == n));
    mo.disp = disp[p];
    // A frozen term stays until the next freeze_wall_taylor (a coupled structure moves the wall
    // within the step).
    if (mo.frozen_dq.size() != mo.disp.size()) mo.frozen_dq.clear();
    // The loads of (T.11) act on the mean wall.
    if (!disp[p].empty()) lv.boundaries[p].centre = mean_centre[p];
  }
}

void freeze_wall_taylor(Level& lv) {
  for (std::size_t p = 0; p < lv.boundaries.size(); ++p) {
    BoundaryMotion& mo = lv.motion[p];
    const FaceView& v = lv.boundaries[p].view;
    if (mo.disp.empty() || !lv.mine(v.block)) continue;
    const FlowBlock& b = lv.blocks[v.block];
    mo.frozen_dq.resize(mo.disp.size());
    for (int m = 0; m < v.nm; ++m)
      for (int l = 0; l < v.nl; ++l)
        mo.frozen_dq[l + v.nl * m] = wall_taylor(b, v, l, m, mo.disp[l + v.nl * m]);
  }
}

}  // namespace sg
