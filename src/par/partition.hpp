// Which rank holds which block of a grid level. Blocks (sub-blocks of the grid, mesh/split.hpp)
// are the unit of work: a rank computes the blocks it owns, and every rank knows every block's
// owner, so that it can address halo messages and gather outputs. The coarse multigrid levels
// have the same blocks as the fine one, so one partition serves every level.
#pragma once
#include <vector>

#include "par/comm.hpp"

namespace sg::par {

struct Partition {
  std::vector<int> owner;  // per block; empty: one rank owns everything
  int me = 0;

  bool owns(int block) const { return owner.empty() || owner[block] == me; }
  int owner_of(int block) const { return owner.empty() ? me : owner[block]; }
};

// Blocks in index order, cut into `ranks` contiguous runs of about equal weight (cells): rank r
// takes the blocks whose middle lies in [r, r + 1) · total / ranks. Contiguous runs keep the
// neighbours of a block mostly on its own rank for a grid cut along one direction.
inline std::vector<int> assign_blocks(const std::vector<long>& weight, int ranks) {
  long total = 0;
  for (long w : weight) total += w;
  std::vector<int> owner(weight.size(), 0);
  long before = 0;
  for (std::size_t b = 0; b < weight.size(); ++b) {
    const double mid = double(before) + 0.5 * double(weight[b]);
    owner[b] = std::min(ranks - 1, int(mid * ranks / double(total > 0 ? total : 1)));
    before += weight[b];
  }
  return owner;
}

// Block arrays to the root rank, for the files it writes: arrays(ib) lists block ib's arrays (a
// vector of std::vector<real>*, as many on every rank); the root's copies of other ranks' blocks
// are resized to the owners' sizes and filled.
template <class Arrays>
void gather_to_root(const Partition& P, int blocks, Arrays&& arrays) {
  if (P.owner.empty()) return;
  auto each = [&](auto&& f) {
    for (int ib = 0; ib < blocks; ++ib) {
      const int o = P.owner_of(ib);
      if (o == 0 || (P.me != 0 && P.me != o)) continue;
      const auto a = arrays(ib);
      for (std::size_t k = 0; k < a.size(); ++k) f(o, int(ib * 32 + k), *a[k]);
    }
  };
  // The sizes first, then the arrays.
  std::vector<real> sizes;
  each([&](int, int, std::vector<real>& a) { sizes.push_back(real(a.size())); });
  {
    Messages msg;
    std::size_t n = 0;
    each([&](int o, int tag, std::vector<real>&) {
      if (P.me == 0)
        msg.receive(&sizes[n++], 1, o, tag);
      else
        msg.send(&sizes[n++], 1, 0, tag);
    });
    msg.wait();
  }
  Messages msg;
  std::size_t n = 0;
  each([&](int o, int tag, std::vector<real>& a) {
    if (P.me == 0) {
      a.resize(std::size_t(sizes[n++]));
      msg.receive(a.data(), a.size(), o, tag);
    } else {
      msg.send(a.data(), a.size(), 0, tag);
    }
  });
  msg.wait();
}

// The partition of this process among the ranks of the run.
inline Partition world_partition(const std::vector<long>& weight) {
  Partition p;
  p.me = rank();
  if (size() > 1) p.owner = assign_blocks(weight, size());
  return p;
}

}  // namespace sg::par
