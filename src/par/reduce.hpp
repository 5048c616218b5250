// Reductions over the parts of a grid level in a fixed order. A part is a unit of the grid that
// the partition never splits: a block (the residual norm) or a boundary patch (the loads). Each
// part's partial result is formed by the rank that owns the part, the partials are gathered on
// every rank, and they are combined in the parts' index order, so a total depends neither on the
// number of threads nor on the number of ranks nor on which rank holds which part.
#pragma once
#include <type_traits>
#include <vector>

#include "par/comm.hpp"
#include "par/dispatch.hpp"

namespace sg::par {

namespace detail {

// A partial result as reals and back: a trivially copyable aggregate of reals, or a vector of
// reals whose length every part shares.
template <class T>
void pack(const T& x, std::vector<real>& out) {
  if constexpr (std::is_same_v<T, std::vector<real>>) {
    out.insert(out.end(), x.begin(), x.end());
  } else {
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) % sizeof(real) == 0);
    const real* r = reinterpret_cast<const real*>(&x);
    out.insert(out.end(), r, r + sizeof(T) / sizeof(real));
  }
}
template <class T>
std::size_t packed_size(const T& like) {
  if constexpr (std::is_same_v<T, std::vector<real>>)
    return like.size();
  else
    return sizeof(T) / sizeof(real);
}
template <class T>
T unpack(const real* r, const T& like) {
  if constexpr (std::is_same_v<T, std::vector<real>>) {
    return T(r, r + like.size());
  } else {
    T x{};
    std::memcpy(static_cast<void*>(&x), r, sizeof(T));
    return x;
  }
}

}  // namespace detail

// total ← add(total, partial(p)) for p = 0, 1, …, n − 1, where owner(p) is the rank that
// computes part p. `total` gives the shape of a partial (a vector's length).
template <class T, class Owner, class Partial, class Add>
T reduce_parts(int n, Owner&& owner, T total, Partial&& partial, Add&& add) {
  if (!distributed()) {
    for (int p = 0; p < n; ++p) add(total, partial(p));
    return total;
  }
  // Each rank sends its parts' partials in index order; every rank places them by owner.
  const std::size_t w = detail::packed_size(total);
  const int me = rank();
  std::vector<real> mine;
  for (int p = 0; p < n; ++p)
    if (owner(p) == me) detail::pack(partial(p), mine);
  const std::vector<real> all = allgather(mine);
  std::vector<const real*> at(n, nullptr);
  std::size_t o = 0;
  for (int r = 0; r < size(); ++r)
    for (int p = 0; p < n; ++p)
      if (owner(p) == r) at[p] = &all[(o++) * w];
  for (int p = 0; p < n; ++p) add(total, detail::unpack(at[p], total));
  return total;
}

// Σ_p partial(p) in index order, from T{}.
template <class T, class Owner, class Partial>
T sum_parts(int n, Owner&& owner, Partial&& partial) {
  return reduce_parts(n, owner, T{}, partial, [](T& s, const T& x) { s += x; });
}

// Per-part lists (the faces of the wall patches, say) concatenated in part order on every rank:
// items(p) is part p's list, called on the rank owner(p).
template <class T, class Owner, class Items>
std::vector<T> gather_parts(int n, Owner&& owner, Items&& items) {
  std::vector<T> out;
  if (!distributed()) {
    for (int p = 0; p < n; ++p) {
      const std::vector<T> x = items(p);
      out.insert(out.end(), x.begin(), x.end());
    }
    return out;
  }
  const int me = rank();
  std::vector<long> len;  // this rank's parts' lengths, in index order
  std::vector<T> mine;
  for (int p = 0; p < n; ++p)
    if (owner(p) == me) {
      const std::vector<T> x = items(p);
      len.push_back(long(x.size()));
      mine.insert(mine.end(), x.begin(), x.end());
    }
  const std::vector<long> lens = allgather(len);  // rank order, each rank's parts in order
  const std::vector<T> all = allgather(mine);
  // Where each part's run starts in `all`, then the runs in part order.
  std::vector<std::size_t> first(n), count(n);
  std::size_t o = 0, k = 0;
  for (int r = 0; r < size(); ++r)
    for (int p = 0; p < n; ++p)
      if (owner(p) == r) {
        first[p] = o;
        count[p] = std::size_t(lens[k++]);
        o += count[p];
      }
  for (int p = 0; p < n; ++p)
    out.insert(out.end(), all.begin() + first[p], all.begin() + first[p] + count[p]);
  return out;
}

}  // namespace sg::par
