// The largest deviation of a multigrid solution from the free stream (uniform-flow tests).
#pragma once
#include <algorithm>
#include <cmath>

#include "solver/multigrid.hpp"

namespace sg::testing {

// max |W − W∞| over the interior cells of every level.
inline real max_deviation(Multigrid& mg, const FlowParams& fp) {
  const State inf = to_conservative(fp.inf, fp.gas);
  real worst = 0;
  for (int l = 0; l < mg.levels(); ++l)
    for (const auto& b : mg.level(l).blocks) {
      const Layout& L = b.lay();
      for (int k = 0; k < L.n.k; ++k)
        for (int j = 0; j < L.n.j; ++j)
          for (int i = 0; i < L.n.i; ++i)
            for (int q = 0; q < NVAR; ++q)
              worst = std::max(worst, std::abs(b.W.c[q][L.idx(i, j, k)] - inf[q]));
    }
  return worst;
}

}  // namespace sg::testing
