// Small grids built in tests: boxes, perturbed curvilinear blocks, split blocks with connections.
#pragma once
#include <cmath>
#include <functional>
#include <random>

#include "mesh/grid.hpp"

namespace sg::testing {

// Block of n cells with node positions map(i/ni, j/nj, k/nk).
inline Block mapped_block(Index3 n, const std::function<Vec3(real, real, real)>& map,
                          const std::string& name = "box") {
  Block b;
  b.name = name;
  b.cells = n;
  b.nodes.resize(std::size_t(n.i + 1) * (n.j + 1) * (n.k + 1));
  for (int k = 0; k <= n.k; ++k)
    for (int j = 0; j <= n.j; ++j)
      for (int i = 0; i <= n.i; ++i)
        b.node(i, j, k) = map(real(i) / n.i, real(j) / n.j, real(k) / n.k);
  return b;
}

// A smooth curvilinear map of the unit cube (sheared, curved, non-orthogonal).
inline Vec3 curved_map(real s, real t, real u) {
  return {s + 0.1 * std::sin(3 * t) + 0.05 * u, t + 0.15 * s * s + 0.1 * std::sin(2 * u),
          u + 0.1 * s * t};
}

// Random node perturbation of the interior nodes (boundary nodes of each block kept, so
// connections still match), amplitude `amp` times the local spacing.
inline void perturb(Block& b, real amp, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<real> u(-1, 1);
  const Index3 n = b.cells;
  const real h = 1.0 / std::max({n.i, n.j, n.k});
  for (int k = 1; k < n.k; ++k)
    for (int j = 1; j < n.j; ++j)
      for (int i = 1; i < n.i; ++i) b.node(i, j, k) += amp * h * Vec3{u(gen), u(gen), u(gen)};
}

// Whole-face patches of one type on all six faces of every block.
inline void all_faces(Grid& g, int block, BcType t, const std::string& name = "bc") {
  for (int s = 0; s < 6; ++s)
    g.patches.push_back({block, whole_face(g.blocks[block], Side(s)), t, name});
}

}  // namespace sg::testing

namespace sg::testing {

// 2D channel with a sin² bump on the lower wall, as a one-cell slab between symmetry planes:
// walls at j = 0 and j = nj, far field at the inlet and outlet.
inline Grid bump_channel(int ni, int nj, real bump = 0.05) {
  Grid g;
  g.blocks.push_back(mapped_block(
      {ni, nj, 1},
      [&](real s, real t, real u) {
        const real x = -1.5 + 4 * s;
        const real lo = (x > 0 && x < 1) ? bump * std::pow(std::sin(M_PI * x), 2) : 0;
        return Vec3{x, lo + t * (2 - lo), 0.1 * u};
      },
      "channel"));
  const Block& b = g.blocks[0];
  g.patches.push_back({0, whole_face(b, Side::JMin), BcType::Wall, "bump"});
  g.patches.push_back({0, whole_face(b, Side::JMax), BcType::Wall, "top"});
  g.patches.push_back({0, whole_face(b, Side::IMin), BcType::Farfield, "inlet"});
  g.patches.push_back({0, whole_face(b, Side::IMax), BcType::Farfield, "outlet"});
  g.patches.push_back({0, whole_face(b, Side::KMin), BcType::Symmetry, "sym"});
  g.patches.push_back({0, whole_face(b, Side::KMax), BcType::Symmetry, "sym"});
  return g;
}

}  // namespace sg::testing

namespace sg::testing {

// Two blocks of n cells covering s ∈ [0, ½] and [½, 1] of `map`, interior nodes perturbed by
// `amp` (boundary nodes kept, so the shared face still matches), joined by a connection on that
// face (both sides), far field on every other face.
inline Grid split_pair(Index3 n, const std::function<Vec3(real, real, real)>& map, real amp = 0,
                       unsigned seed = 1) {
  Grid g;
  g.blocks.push_back(mapped_block(
      n, [&](real s, real t, real u) { return map(0.5 * s, t, u); }, "a"));
  g.blocks.push_back(mapped_block(
      n, [&](real s, real t, real u) { return map(0.5 + 0.5 * s, t, u); }, "b"));
  if (amp > 0) {
    perturb(g.blocks[0], amp, seed);
    perturb(g.blocks[1], amp, seed + 1);
  }
  for (int b = 0; b < 2; ++b)
    for (int s = 0; s < 6; ++s)
      if (!(b == 0 && Side(s) == Side::IMax) && !(b == 1 && Side(s) == Side::IMin))
        g.patches.push_back({b, whole_face(g.blocks[b], Side(s)), BcType::Farfield, "farfield"});
  const FaceRange a_face = whole_face(g.blocks[0], Side::IMax);
  const FaceRange b_face = whole_face(g.blocks[1], Side::IMin);
  g.connections.push_back({0, 1, a_face, b_face, {1, 2, 3}, "cut"});
  g.connections.push_back({1, 0, b_face, a_face, {1, 2, 3}, "cut"});
  return g;
}

}  // namespace sg::testing
