// Memory layout of one block's cell-centred arrays: cells 0..n-1 per direction plus NG ghost layers
// on each side, i fastest. The face on the low side of cell (i,j,k) in direction d shares the flat
// index of that cell, so face d between cells idx - stride(d) and idx is stored at idx.
#pragma once
#include <cstddef>

#include "core/types.hpp"
#include "par/dispatch.hpp"

namespace sg {

inline constexpr int NG = 2;  // ghost layers: the JST fourth difference reaches two cells out

struct Layout {
  Index3 n;            // interior cells
  long sj = 0, sk = 0;  // strides of j and k (stride of i is 1)
  long size = 0;

  Layout() = default;
  explicit Layout(Index3 cells) : n(cells) {
    sj = n.i + 2 * NG;
    sk = sj * (n.j + 2 * NG);
    size = sk * (n.k + 2 * NG);
  }
  long idx(int i, int j, int k) const { return (i + NG) + (j + NG) * sj + (k + NG) * sk; }
  long idx(Index3 c) const { return idx(c.i, c.j, c.k); }
  long stride(int d) const { return d == 0 ? 1 : (d == 1 ? sj : sk); }
  Index3 cell(long flat) const {
    return {int(flat % sj) - NG, int((flat / sj) % (sk / sj)) - NG, int(flat / sk) - NG};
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
