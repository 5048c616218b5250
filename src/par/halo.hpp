// The halo exchange: the ghost cells of a block that lie inside another block are copies of that
// block's interior cells. A Halo is the list of those copies for one grid level, built once from
// the grid's connections (solver/level.cpp); exchange() is the only place that moves ghost data
// between blocks. Where the two blocks of a copy live on different ranks (par/partition.hpp) the
// copy is a message, so the kernels that read the ghosts never know about ranks.
#pragma once
#include <array>
#include <vector>

#include "core/types.hpp"
#include "par/partition.hpp"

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
  Partition part;  // the blocks' owners: a copy between two ranks is a message
  // Message buffers, one per copy that crosses ranks (kept to avoid allocating per exchange).
  mutable std::vector<std::vector<real>> buffer;
};

namespace detail {

// a[dst] ← b[src] for every copy, components q < n, b's component src_q(q): local copies where
// one rank owns both blocks, a message per copy (tag: its index) where they differ. The
// receives and sends are posted first, the local copies run while the messages travel.
template <class Arrays, class SrcComponent>
void exchange(const Halo& h, int n, Arrays&& arrays, SrcComponent&& src_q) {
  const Partition& P = h.part;
  if (P.owner.empty()) {
    for (const HaloCopy& cc : h.copies)
      for (int q = 0; q < n; ++q) {
        real* dst = arrays(cc.block_a, q);
        const real* src = arrays(cc.block_b, src_q(cc, q));
        for (std::size_t m = 0; m < cc.dst.size(); ++m) dst[cc.dst[m]] = src[cc.src[m]];
      }
    return;
  }
  h.buffer.resize(h.copies.size());
  Messages msg;
  for (std::size_t k = 0; k < h.copies.size(); ++k) {
    const HaloCopy& cc = h.copies[k];
    const bool mine_a = P.owns(cc.block_a), mine_b = P.owns(cc.block_b);
    if (mine_a == mine_b) continue;
    std::vector<real>& buf = h.buffer[k];
    buf.resize(cc.dst.size() * std::size_t(n));
    if (mine_a) {
      msg.receive(buf.data(), buf.size(), P.owner_of(cc.block_b), int(k));
    } else {
      for (int q = 0; q < n; ++q) {
        const real* src = arrays(cc.block_b, src_q(cc, q));
        real* out = buf.data() + q * cc.src.size();
        for (std::size_t m = 0; m < cc.src.size(); ++m) out[m] = src[cc.src[m]];
      }
      msg.send(buf.data(), buf.size(), P.owner_of(cc.block_a), int(k));
    }
  }
  for (const HaloCopy& cc : h.copies) {
    if (!P.owns(cc.block_a) || !P.owns(cc.block_b)) continue;
    for (int q = 0; q < n; ++q) {
      real* dst = arrays(cc.block_a, q);
      const real* src = arrays(cc.block_b, src_q(cc, q));
      for (std::size_t m = 0; m < cc.dst.size(); ++m) dst[cc.dst[m]] = src[cc.src[m]];
    }
  }
  msg.wait();
  for (std::size_t k = 0; k < h.copies.size(); ++k) {
    const HaloCopy& cc = h.copies[k];
    if (!P.owns(cc.block_a) || P.owns(cc.block_b)) continue;
    const std::vector<real>& buf = h.buffer[k];
    for (int q = 0; q < n; ++q) {
      real* dst = arrays(cc.block_a, q);
      const real* in = buf.data() + q * cc.dst.size();
      for (std::size_t m = 0; m < cc.dst.size(); ++m) dst[cc.dst[m]] = in[m];
    }
  }
}

}  // namespace detail

// Fills the ghosts of n component arrays per block: arrays(block, q) is component q < n of a
// block (a pointer to its flat layout-indexed data; called only for blocks this rank owns).
template <class Arrays>
void exchange(const Halo& h, int n, Arrays&& arrays) {
  detail::exchange(h, n, arrays, [](const HaloCopy&, int q) { return q; });
}

// The same for a quantity with one array per grid direction: a's direction d takes b's
// direction dir_map[d].
template <class Arrays>
void exchange_directional(const Halo& h, Arrays&& arrays) {
  detail::exchange(h, 3, arrays, [](const HaloCopy& cc, int d) { return cc.dir_map[d]; });
}

}  // namespace sg::par
