// Memory layout of one block's cell-centred arrays: cells 0..n-1 per direction plus NG ghost layers
// on each side of every active direction, i fastest. The face on the low side of cell (i,j,k) in
// direction d shares the flat index of that cell, so face d between cells idx - stride(d) and idx
// is stored at idx. An inactive direction (a one-cell slab between symmetry planes) has no ghosts
// and no face arrays: nothing crosses it, and a 2D case costs no more memory than a 2D code.
#pragma once
#include <array>
#include <cstddef>

#include "core/types.hpp"
#include "par/dispatch.hpp"

namespace sg {

inline constexpr int NG = 2;  // ghost layers: the JST fourth difference reaches two cells out

struct Layout {
  Index3 n;              // interior cells
  Index3 g{NG, NG, NG};  // ghost layers per direction (0 in inactive directions)
  long sj = 0, sk = 0;   // strides of j and k (stride of i is 1)
  long size = 0;

  Layout() = default;
  explicit Layout(Index3 cells, std::array<bool, 3> active = {true, true, true}) : n(cells) {
    for (int d = 0; d < 3; ++d) g[d] = active[d] ? NG : 0;
    sj = n.i + 2 * g.i;
    sk = sj * (n.j + 2 * g.j);
    size = sk * (n.k + 2 * g.k);
  }
  long idx(int i, int j, int k) const { return (i + g.i) + (j + g.j) * sj + (k + g.k) * sk; }
  long idx(Index3 c) const { return idx(c.i, c.j, c.k); }
  long stride(int d) const { return d == 0 ? 1 : (d == 1 ? sj : sk); }
  Index3 cell(long flat) const {
    return {int(flat % sj) - g.i, int((flat / sj) % (sk / sj)) - g.j, int(flat / sk) - g.k};
  }
  par::Box interior() const { return {{0, 0, 0}, n}; }
  // Faces normal to d: n_d + 1 of them along d, interior range in the others.
  par::Box faces(int d) const {
    par::Box b = interior();
    b.hi[d] += 1;
    return b;
  }
};

}  // namespace sg
