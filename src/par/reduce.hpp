// Reductions over the parts of a grid level in a fixed order. A part is a unit of the grid that
// the partition never splits: a block (the residual norm) or a boundary patch (the loads). Each
// part's partial result is formed where the part lives, and the partials are combined in the
// parts' index order, so a total depends neither on the number of threads nor on which worker
// holds which part. A distributed run gathers the partials before the same ordered combination.
#pragma once
#include <vector>

#include "par/dispatch.hpp"

namespace sg::par {

// total ← add(total, partial(p)) for p = 0, 1, …, n − 1.
template <class T, class Partial, class Add>
T reduce_parts(int n, T total, Partial&& partial, Add&& add) {
  for (int p = 0; p < n; ++p) add(total, partial(p));
  return total;
}

// Σ_p partial(p) in index order, from T{}.
template <class T, class Partial>
T sum_parts(int n, Partial&& partial) {
  return reduce_parts(n, T{}, partial, [](T& s, const T& x) { s += x; });
}

}  // namespace sg::par
