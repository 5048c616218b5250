#include "mesh/metrics.hpp"

#include <cmath>

#include "core/error.hpp"

namespace sg {

namespace {

Vec3 face_area(const Block& b, int d, Index3 n0, Vec3* centre) {
  const int t1 = (d + 1) % 3, t2 = (d + 2) % 3;
  Index3 n1 = n0, n2 = n0, n3 = n0;
  n1[t1] += 1;
  n2[t1] += 1;
  n2[t2] += 1;
  n3[t2] += 1;
  const Vec3 xa = b.node(n0.i, n0.j, n0.k), xb = b.node(n1.i, n1.j, n1.k);
  const Vec3 xc = b.node(n2.i, n2.j, n2.k), xd = b.node(n3.i, n3.j, n3.k);
  if (centre) *centre = 0.25 * (xa + xb + xc + xd);
  return 0.5 * cross(xc - xa, xd - xb);
}

}  // namespace

Vec3 face_area(const Block& b, int d, Index3 n0) {
  return face_area(b, d, n0, nullptr);
}

Vec3 face_centre(const Block& b, int d, Index3 n0) {
  const int t1 = (d + 1) % 3, t2 = (d + 2) % 3;
  Vec3 x{};
  for (int a = 0; a < 2; ++a)
    for (int c = 0; c < 2; ++c) {
      Index3 q = n0;
      q[t1] += a;
      q[t2] += c;
      x += b.node(q.i, q.j, q.k);
    }
  return 0.25 * x;
}

real hex_volume(const Vec3 x[8]) {
  // V = ⅓ Σ_f (x̄_f − x_c)·S_f over the six bilinear faces, outward.
  Vec3 xc{};
  for (int n = 0; n < 8; ++n) xc += x[n];
  xc = 0.125 * xc;
  real v = 0;
  for (int d = 0; d < 3; ++d) {
    const int t1 = (d + 1) % 3, t2 = (d + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      auto node = [&](int a, int b) {
        int idx[3];
        idx[d] = side;
        idx[t1] = a;
        idx[t2] = b;
        return x[idx[0] + 2 * idx[1] + 4 * idx[2]];
      };
      const Vec3 xa = node(0, 0), xb = node(1, 0), xcn = node(1, 1), xd = node(0, 1);
      const Vec3 s = 0.5 * cross(xcn - xa, xd - xb);
      const Vec3 xf = 0.25 * (xa + xb + xcn + xd);
      v += (side ? 1.0 : -1.0) * dot(xf - xc, s);
    }
  }
  return v / 3.0;
}

std::array<std::vector<real>, 3> swept_volumes(const Block& b, const Block& to,
                                               const BlockGeometry& g) {
  const Layout& L = g.lay;
  std::array<std::vector<real>, 3> dv;
  for (int d = 0; d < 3; ++d) {
    if (!g.active[d]) continue;
    dv[d].assign(L.size, 0.0);
    const int t1 = (d + 1) % 3, t2 = (d + 2) % 3;
    par::for_each(L.faces(d), [&](int i, int j, int k) {
      // Hexahedron (t1, t2, time): old face at the bottom, new face at the top. With
      // t1 × t2 = +d it is right-handed when the face moves along +S.
      Vec3 x[8];
      for (int c = 0; c < 8; ++c) {
        Index3 n{i, j, k};
        n[t1] += c & 1;
        n[t2] += (c >> 1) & 1;
        x[c] = (c & 4 ? to : b).node(n.i, n.j, n.k);
      }
      dv[d][L.idx(i, j, k)] = hex_volume(x);
    });
  }
  return dv;
}

BlockGeometry layout_only(const Block& b, std::array<bool, 3> active) {
  BlockGeometry g;
  g.lay = Layout(b.cells, active);
  g.active = active;
  return g;
}

BlockGeometry compute_geometry(const Block& b, const std::string& source,
                               std::array<bool, 3> active) {
  BlockGeometry g;
  g.lay = Layout(b.cells, active);
  g.active = active;
  const Layout& L = g.lay;
  for (int d = 0; d < 3; ++d)
    for (int c = 0; c < 3 && active[d]; ++c) g.S[d][c].assign(L.size, 0.0);
  for (int d = 0; d < 3; ++d) {
    if (!active[d]) continue;
    par::for_each(L.faces(d), [&](int i, int j, int k) {
      const Vec3 s = face_area(b, d, {i, j, k}, nullptr);
      const long f = L.idx(i, j, k);
      g.S[d][0][f] = s.x;
      g.S[d][1][f] = s.y;
      g.S[d][2][f] = s.z;
    });
  }
  const long nc = b.cell_count();
  g.vol.assign(L.size, 0.0);
  g.centre.assign(nc, Vec3{});
  const Index3 n = b.cells;
  par::for_each(L.interior(), [&](int i, int j, int k) {
    const long c = i + long(n.i) * (j + long(n.j) * k);
    Vec3 x[8];
    for (int n8 = 0; n8 < 8; ++n8) x[n8] = b.node(i + (n8 & 1), j + ((n8 >> 1) & 1), k + (n8 >> 2));
    Vec3 xc{};
    for (const Vec3& p : x) xc += p;
    xc = 0.125 * xc;
    g.vol[L.idx(i, j, k)] = hex_volume(x);
    g.centre[c] = xc;
  });
  for (long c = 0; c < nc; ++c) {
    const int i = int(c % n.i), j = int((c / n.i) % n.j), k = int(c / (long(n.i) * n.j));
    if (!(g.vol[L.idx(i, j, k)] > 0.0)) {
      input_error(
          "{}: block '{}': cell ({}, {}, {}) at ({:.6g}, {:.6g}, {:.6g}) has volume {:.3e}; "
          "expected a positive volume (right-handed i, j, k and no folded cells)",
          source, b.name, i, j, k, g.centre[c].x, g.centre[c].y, g.centre[c].z,
          g.vol[L.idx(i, j, k)]);
    }
  }
  return g;
}

real max_closure_error(const BlockGeometry& g) {
  const Layout& L = g.lay;
  real worst = 0;
  for (int k = 0; k < L.n.k; ++k)
    for (int j = 0; j < L.n.j; ++j)
      for (int i = 0; i < L.n.i; ++i) {
        const long c = L.idx(i, j, k);
        Vec3 sum{};
        real scale = 0;
        for (int d = 0; d < 3; ++d) {
          if (!g.active[d]) continue;  // an extruded slab: its two faces are equal and opposite
          const Vec3 lo = g.face(d, c), hi = g.face(d, c + L.stride(d));
          sum += hi - lo;
          scale += norm(lo) + norm(hi);
        }
        worst = std::max(worst, norm(sum) / (scale / 6));  // relative to the mean face area
      }
  return worst;
}

}  // namespace sg
