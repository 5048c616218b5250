#include "mesh/split.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/error.hpp"

namespace sg {

namespace {

Index3 lo_corner(const FaceRange& r) {
  return {std::min(r.begin.i, r.end.i), std::min(r.begin.j, r.end.j), std::min(r.begin.k, r.end.k)};
}
Index3 hi_corner(const FaceRange& r) {
  return {std::max(r.begin.i, r.end.i), std::max(r.begin.j, r.end.j), std::max(r.begin.k, r.end.k)};
}

// The cut: block `ib` is divided at node `at` of direction d; the upper part becomes block `nb`.
struct Cut {
  int ib, d, at, n, nb;  // n: the block's cells along d
};

// The part of an ascending node range on block ib that lies on one side of the cut, in that
// side's own indices; false if that side holds none of it (a face on the other side, or a range
// along d that ends at the cut).
bool side_part(const Cut& c, Index3 lo, Index3 hi, bool upper, Index3& plo, Index3& phi) {
  const int d = c.d;
  plo = lo, phi = hi;
  if (lo[d] == hi[d]) {  // a face of the block normal to d (index 0 or n): all on one side
    if ((lo[d] > c.at) != upper) return false;
  } else if (upper) {
    if (hi[d] <= c.at) return false;
    plo[d] = std::max(lo[d], c.at);
  } else {
    if (lo[d] >= c.at) return false;
    phi[d] = std::min(hi[d], c.at);
  }
  if (upper) plo[d] -= c.at, phi[d] -= c.at;
  return true;
}

// The pieces of connection k once its side a (on block c.ib, original indices) is cut: side a
// ascending, side b the images of its corners, as CGNS has it.
std::vector<Connection> cut_side_a(const Connection& k, const Cut& c) {
  if (k.block_a != c.ib) return {k};
  const Index3 lo = lo_corner(k.range_a), hi = hi_corner(k.range_a);
  std::vector<Connection> out;
  for (bool upper : {false, true}) {
    Index3 plo, phi;
    if (!side_part(c, lo, hi, upper, plo, phi)) continue;
    Connection p = k;
    // Images of the piece's corners under the original map (in the original indices of a).
    Index3 olo = plo, ohi = phi;
    if (upper) olo[c.d] += c.at, ohi[c.d] += c.at;
    p.range_b = {map_node(k, olo), map_node(k, ohi)};
    p.range_a = {plo, phi};
    p.block_a = upper ? c.nb : c.ib;
    out.push_back(p);
  }
  return out;
}

}  // namespace

Grid split_block(const Grid& g, int ib, int d, int at) {
  SG_ASSERT(ib >= 0 && ib < int(g.blocks.size()) && d >= 0 && d < 3);
  const Block& b = g.blocks[ib];
  const int n = b.cells[d];
  if (at < 2 || at > n - 2)
    throw std::logic_error(
        fmt::format("split_block: block '{}' has {} cells along {}; cannot cut "
                    "at node {}",
                    b.name, n, "ijk"[d], at));
  const Cut c{ib, d, at, n, int(g.blocks.size())};
  Grid out;
  out.blocks = g.blocks;
  // The two parts' nodes.
  Block lower, upper;
  lower.name = b.name;
  upper.name = fmt::format("{}_{}{}", b.name, "ijk"[d], at);
  lower.cells = upper.cells = b.cells;
  lower.cells[d] = at;
  upper.cells[d] = n - at;
  lower.parent = upper.parent = b.parent < 0 ? ib : b.parent;
  lower.origin = upper.origin = b.origin;
  upper.origin[d] += at;
  out.whole = g.whole ? g.whole : std::make_shared<const Grid>(g);
  for (Block* part : {&lower, &upper}) {
    part->nodes.resize(std::size_t(part->cells.i + 1) * (part->cells.j + 1) * (part->cells.k + 1));
    const int off = part == &upper ? at : 0;
    for (int k = 0; k <= part->cells.k; ++k)
      for (int j = 0; j <= part->cells.j; ++j)
        for (int i = 0; i <= part->cells.i; ++i) {
          Index3 o{i, j, k};
          o[d] += off;
          part->node(i, j, k) = b.node(o.i, o.j, o.k);
        }
  }
  out.blocks[ib] = std::move(lower);
  out.blocks.push_back(std::move(upper));
  // Patches: each divided between the parts.
  for (const BoundaryPatch& p : g.patches) {
    if (p.block != ib) {
      out.patches.push_back(p);
      continue;
    }
    const Index3 lo = lo_corner(p.range), hi = hi_corner(p.range);
    for (bool up : {false, true}) {
      Index3 plo, phi;
      if (!side_part(c, lo, hi, up, plo, phi)) continue;
      BoundaryPatch q = p;
      q.block = up ? c.nb : ib;
      q.range = {plo, phi};
      out.patches.push_back(q);
    }
  }
  // Connections: side a cut, then side b (through the reverse view), each side stored once.
  for (const Connection& k : g.connections)
    for (const Connection& p : cut_side_a(k, c)) {
      if (p.block_b != ib) {
        out.connections.push_back(p);
        continue;
      }
      for (const Connection& r : cut_side_a(reverse_connection(p), c)) {
        const Connection back = reverse_connection(r);
        out.connections.push_back(back);
      }
    }
  // The cut itself, both sides.
  Connection cut;
  cut.block_a = ib;
  cut.block_b = c.nb;
  cut.range_a = whole_face(out.blocks[ib], make_side(d, true));
  cut.range_b = whole_face(out.blocks[c.nb], make_side(d, false));
  cut.name = b.name + "_cut";
  out.connections.push_back(cut);
  out.connections.push_back(reverse_connection(cut));
  return out;
}

namespace {

// Cuts the largest block with more than `above` cells that can still be cut, across its longest
// direction that allows it, at the multiple of `multiple` nearest its middle; false if none can.
bool cut_largest(Grid& g, long above, int multiple) {
  int best = -1, best_d = -1, best_at = 0;
  long best_cells = above;
  for (std::size_t ib = 0; ib < g.blocks.size(); ++ib) {
    const Block& b = g.blocks[ib];
    if (b.cell_count() <= best_cells) continue;
    int dir = -1, at = 0;
    for (int d = 0; d < 3; ++d) {
      const int n = b.cells[d];
      const int mid = std::max(1, int(std::lround(real(n) / (2 * multiple)))) * multiple;
      if (mid < 2 || n - mid < 2 || mid % multiple != 0 || (n - mid) % multiple != 0) continue;
      if (dir < 0 || n > b.cells[dir]) dir = d, at = mid;
    }
    if (dir < 0) continue;
    best = int(ib), best_d = dir, best_at = at, best_cells = b.cell_count();
  }
  if (best < 0) return false;
  g = split_block(g, best, best_d, best_at);
  return true;
}

}  // namespace

Grid split_blocks(const Grid& g, long max_cells, int multiple) {
  SG_ASSERT(max_cells > 0 && multiple > 0);
  Grid out = g;
  while (cut_largest(out, max_cells, multiple)) {
  }
  return out;
}

Grid split_into(const Grid& g, int count, int multiple) {
  SG_ASSERT(multiple > 0);
  Grid out = g;
  while (int(out.blocks.size()) < count && cut_largest(out, 0, multiple)) {
  }
  return out;
}

}  // namespace sg
