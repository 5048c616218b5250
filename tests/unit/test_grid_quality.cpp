// Grid quality (mesh/quality.hpp) on grids whose figures are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesh/quality.hpp"

using namespace sg;

namespace {

// A block of n cells whose node (i, j, k) is at map(i, j, k).
template <class Map>
Grid block_grid(Index3 n, Map&& map) {
  Block b;
  b.name = "box";
  b.cells = n;
  b.nodes.resize(std::size_t(n.i + 1) * (n.j + 1) * (n.k + 1));
  for (int k = 0; k <= n.k; ++k)
    for (int j = 0; j <= n.j; ++j)
      for (int i = 0; i <= n.i; ++i) b.node(i, j, k) = map(i, j, k);
  Grid g;
  g.blocks.push_back(std::move(b));
  return g;
}

}  // namespace

TEST(GridQuality, UniformBoxIsPerfect) {
  const GridQuality q = grid_quality(block_grid({4, 3, 2}, [](int i, int j, int k) {
    return Vec3{0.5 * i, 0.5 * j, 0.5 * k};
  }));
  EXPECT_NEAR(q.max_aspect_ratio.value, 1, 1e-14);
  EXPECT_NEAR(q.max_skew_deg.value, 0, 1e-12);
  EXPECT_NEAR(q.max_volume_ratio.value, 1, 1e-14);
  EXPECT_NEAR(q.min_volume.value, 0.125, 1e-15);
}

TEST(GridQuality, StretchedShearedSlab) {
  // Cells 1 wide in x, growing by 1.2 per row in y, sheared by 30° (x += y tan 30°), one cell in
  // z (a 2D slab: its thickness takes no part).
  const real t = std::tan(std::numbers::pi / 6);
  const auto y = [](int j) { return (std::pow(1.2, j) - 1) / 0.2 * 0.1; };
  const GridQuality q = grid_quality(block_grid({5, 6, 1}, [&](int i, int j, int k) {
    return Vec3{i + y(j) * t, y(j), 7.0 * k};
  }));
  // Row j is h_j = 0.1 · 1.2^j high, so its sheared side is h_j / cos 30° long against the cells'
  // width 1: the worst aspect ratio is the first row's.
  const real h0 = 0.1;
  EXPECT_NEAR(q.max_aspect_ratio.value, 1 / (h0 / std::cos(std::numbers::pi / 6)), 1e-12);
  EXPECT_NEAR(q.max_skew_deg.value, 30, 1e-10);
  EXPECT_NEAR(q.max_volume_ratio.value, 1.2, 1e-12);
  EXPECT_NEAR(q.min_volume.value, h0 * 7.0, 1e-13);
  EXPECT_EQ(q.min_volume.where.rfind("block 'box' cell (", 0), 0u);
  EXPECT_NE(q.min_volume.where.find(", 0, 0)"), std::string::npos);  // in the first row
}
