#include "motion/wall_motion.hpp"

#include <cmath>

#include "mesh/metrics.hpp"

namespace sg {

namespace {

real blend(real s) {
  return 1 - s * s * (3 - 2 * s);
}

bool on_wall(const Grid& g, int ib, int i, int k) {
  for (const auto& p : g.patches)
    if (p.block == ib && p.type == BcType::Wall && p.range.begin.j == 0 && p.range.end.j == 0 &&
        i >= p.range.begin.i && i <= p.range.end.i && k >= p.range.begin.k && k <= p.range.end.k)
      return true;
  return false;
}

void deform_block(const Grid& base, int ib, const SurfaceMotion& m, Block& out) {
  const Block& b = base.blocks[ib];
  const Index3 n = b.node_dims();
  for (int k = 0; k < n.k; ++k) {
    // Foot displacements along jmin.
    std::vector<Vec3> foot(n.i);
    std::vector<int> wall(n.i, 0);
    for (int i = 0; i < n.i; ++i) wall[i] = on_wall(base, ib, i, k);
    for (int i = 0; i < n.i; ++i) {
      if (wall[i]) {
        foot[i] = m.displacement(b.node(i, 0, k));
        continue;
      }
      // Nearest wall foot along i (searching both ways), faded with the arc length along the cut.
      int best = -1;
      for (int dist = 1; dist < n.i && best < 0; ++dist) {
        if (i - dist >= 0 && wall[i - dist])
          best = i - dist;
        else if (i + dist < n.i && wall[i + dist])
          best = i + dist;
      }
      if (best < 0) continue;
      const int step = best < i ? 1 : -1, end = best < i ? n.i - 1 : 0;
      real along = 0, total = 0;
      for (int a = best; a != end; a += step) {
        const real len = norm(b.node(a + step, 0, k) - b.node(a, 0, k));
        total += len;
        if ((step > 0 && a < i) || (step < 0 && a > i)) along += len;
      }
      foot[i] = blend(total > 0 ? along / total : 1) * m.displacement(b.node(best, 0, k));
    }
    for (int i = 0; i < n.i; ++i) {
      real total = 0;
      for (int j = 1; j < n.j; ++j) total += norm(b.node(i, j, k) - b.node(i, j - 1, k));
      real along = 0;
      for (int j = 0; j < n.j; ++j) {
        if (j > 0) along += norm(b.node(i, j, k) - b.node(i, j - 1, k));
        out.node(i, j, k) = b.node(i, j, k) + blend(along / total) * foot[i];
      }
    }
  }
}

// A symmetry plane stays a plane: deformed nodes on a Symmetry patch of block ib lose the part of
// their displacement normal to it (a mode with a spanwise component, e.g. the AGARD 445.6 set,
// would otherwise move the root plane and sweep volume through the symmetry condition).
void keep_in_symmetry_planes(const Grid& base, int ib, Block& out) {
  const Block& b = base.blocks[ib];
  for (const auto& p : base.patches) {
    if (p.block != ib || p.type != BcType::Symmetry) continue;
    const Vec3 S = face_area(b, side_dir(p.range.side(b)), p.range.begin);
    const Vec3 nh = (1 / norm(S)) * S;
    for (int k = p.range.begin.k; k <= p.range.end.k; ++k)
      for (int j = p.range.begin.j; j <= p.range.end.j; ++j)
        for (int i = p.range.begin.i; i <= p.range.end.i; ++i) {
          const real dn = dot(out.node(i, j, k) - b.node(i, j, k), nh);
          if (dn != 0) out.node(i, j, k) -= dn * nh;  // untouched (same bits) when in plane
        }
  }
}

}  // namespace

Grid moved_grid(const Grid& base, const SurfaceMotion& m) {
  if (base.whole) {
    // Sub-blocks take their nodes from the deformed uncut grid.
    const Grid whole = moved_grid(*base.whole, m);
    Grid g = base;
    for (std::size_t ib = 0; ib < g.blocks.size(); ++ib) {
      Block& b = g.blocks[ib];
      const Block& w = whole.blocks[b.parent < 0 ? ib : std::size_t(b.parent)];
      const Index3 n = b.node_dims();
      for (int k = 0; k < n.k; ++k)
        for (int j = 0; j < n.j; ++j)
          for (int i = 0; i < n.i; ++i)
            b.node(i, j, k) = w.node(b.origin.i + i, b.origin.j + j, b.origin.k + k);
    }
    return g;
  }
  Grid g = base;
  for (std::size_t ib = 0; ib < g.blocks.size(); ++ib) {
    Block& b = g.blocks[ib];
    if (m.rigid) {
      for (std::size_t n = 0; n < b.nodes.size(); ++n)
        b.nodes[n] = m.position(base.blocks[ib].nodes[n]);
    } else {
      deform_block(base, int(ib), m, b);
      keep_in_symmetry_planes(base, int(ib), b);
    }
  }
  return g;
}

WallArrays transpiration_wall(const Grid& base, const SurfaceMotion& m) {
  WallArrays w;
  w.area.resize(base.patches.size());
  w.vbn.resize(base.patches.size());
  w.centre.resize(base.patches.size());
  w.disp.resize(base.patches.size());
  w.mean_centre.resize(base.patches.size());
  for (std::size_t p = 0; p < base.patches.size(); ++p) {
    const BoundaryPatch& bp = base.patches[p];
    if (bp.type != BcType::Wall) continue;
    const Block& b = base.blocks[bp.block];
    const Side side = bp.range.side(b);
    const int d = side_dir(side), t1 = (d + 1) % 3, t2 = (d + 2) % 3;
    const real sign = side_high(side) ? -1 : 1;
    // The four displaced nodes of each face, in a block-shaped scratch holding the face's nodes.
    Block moved;
    moved.cells = {1, 1, 1};
    moved.nodes.resize(8);
    for (int mm = bp.range.begin[t2]; mm < bp.range.end[t2]; ++mm)
      for (int ll = bp.range.begin[t1]; ll < bp.range.end[t1]; ++ll) {
        Index3 n0 = bp.range.begin;
        n0[t1] = ll;
        n0[t2] = mm;
        Vec3 vel{}, xc{}, x0c{}, dte{};
        for (int c = 0; c < 4; ++c) {
          Index3 q = n0;
          q[t1] += c & 1;
          q[t2] += c >> 1;
          Index3 local{0, 0, 0};
          local[t1] = c & 1;
          local[t2] = c >> 1;
          const Vec3 x0 = b.node(q.i, q.j, q.k);
          moved.node(local.i, local.j, local.k) = m.position(x0);
          vel += 0.25 * m.velocity(x0);
          xc += 0.25 * moved.node(local.i, local.j, local.k);
          x0c += 0.25 * x0;
          // The second-order wall's displacement is taken relative to the trailing edge (the ends
          // of the wall's i range at this span station, docs/theory.md §7b).
          if (d != 0) {
            Index3 qa = q, qb = q;
            qa.i = bp.range.begin.i;
            qb.i = bp.range.end.i;
            dte += 0.125 * (m.displacement(b.node(qa.i, qa.j, qa.k)) +
                            m.displacement(b.node(qb.i, qb.j, qb.k)));
          }
        }
        w.centre[p].push_back(xc);
        w.disp[p].push_back(xc - x0c - dte);
        w.mean_centre[p].push_back(x0c);
        const Vec3 S = face_area(moved, d, {0, 0, 0});
        w.area[p].push_back(S);
        w.vbn[p].push_back(dot(vel, (sign / norm(S)) * S));
      }
  }
  return w;
}

}  // namespace sg
