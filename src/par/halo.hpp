// The halo exchange: the ghost cells of a block that lie inside another block are copies of that
// block's interior cells. A Halo is the list of those copies for one grid level, built once from
// the grid's connections (solver/level.cpp); exchange() is the only place that moves ghost data
// between blocks, so a distributed run replaces these loops by messages without touching the
// kernels that read the ghosts.
#pragma once
#include <array>
#include <vector>

#include "core/types.hpp"

namespace sg::par {

// Ghost cells of block a filled from interior cells of block b: a[dst[n]] ← b[src[n]] for every
// component. dir_map maps a's grid directions to b's (for directional quantities such as the
// spectral radii, whose i component in a may be the j component in b).
struct HaloCopy {
  int block_a = 0, block_b = 0;
  std::vector<long> dst, src;
  std::array<int, 3> dir_map{0, 1, 2};
};

struct Halo {
  std::vector<HaloCopy> copies;
};

// Fills the ghosts of n component arrays per block: arrays(block, q) is component q < n of a
// block (a pointer to its flat layout-indexed data).
template <class Arrays>
void exchange(const Halo& h, int n, Arrays&& arrays) {
  for (const HaloCopy& cc : h.copies)
    for (int q = 0; q < n; ++q) {
      real* dst = arrays(cc.block_a, q);
      const real* src = arrays(cc.block_b, q);
      for (std::size_t m = 0; m < cc.dst.size(); ++m) dst[cc.dst[m]] = src[cc.src[m]];
    }
}

// The same for a quantity with one array per grid direction: a's direction d takes b's
// direction dir_map[d].
template <class Arrays>
void exchange_directional(const Halo& h, Arrays&& arrays) {
  for (const HaloCopy& cc : h.copies)
    for (int d = 0; d < 3; ++d) {
      real* dst = arrays(cc.block_a, d);
      const real* src = arrays(cc.block_b, cc.dir_map[d]);
      for (std::size_t m = 0; m < cc.dst.size(); ++m) dst[cc.dst[m]] = src[cc.src[m]];
    }
}

}  // namespace sg::par
