#include "mesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "mesh/metrics.hpp"
#include "par/comm.hpp"

namespace sg {

namespace {

std::string cell_name(const Block& b, int i, int j, int k) {
  return fmt::format("block '{}' cell ({}, {}, {})", b.name, i, j, k);
}

}  // namespace

GridQuality grid_quality(const Grid& g) {
  std::vector<BlockGeometry> geos;
  std::vector<const BlockGeometry*> ptr;
  for (const Block& b : g.blocks) geos.push_back(compute_geometry(b, "grid quality"));
  for (const auto& geo : geos) ptr.push_back(&geo);
  return grid_quality(g, ptr);
}

namespace {

// The worst cells of one block: value and cell per figure (aspect ratio, skew, volume ratio,
// minimum volume), in the order GridQuality lists them.
struct BlockWorst {
  long block = 0;
  real value[4] = {1, 0, 1, std::numeric_limits<real>::infinity()};
  int cell[4][3] = {};
};

BlockWorst block_worst(const Block& b, const BlockGeometry& geo, long ib) {
  BlockWorst w;
  w.block = ib;
  const Layout& L = geo.lay;
  auto take = [&](int f, real v, int i, int j, int k, bool larger) {
    if (larger ? v > w.value[f] : v < w.value[f]) {
      w.value[f] = v;
      w.cell[f][0] = i, w.cell[f][1] = j, w.cell[f][2] = k;
    }
  };
  std::array<bool, 3> dirs{};
  for (int d = 0; d < 3; ++d) dirs[d] = b.cells[d] > 1;
  for (int k = 0; k < b.cells.k; ++k)
    for (int j = 0; j < b.cells.j; ++j)
      for (int i = 0; i < b.cells.i; ++i) {
        const Index3 n0{i, j, k};
        std::array<Vec3, 3> e{};
        real lo = std::numeric_limits<real>::infinity(), hi = 0;
        for (int d = 0; d < 3; ++d) {
          if (!dirs[d]) continue;
          Index3 n1 = n0;
          n1[d] += 1;
          e[d] = face_centre(b, d, n1) - face_centre(b, d, n0);
          lo = std::min(lo, norm(e[d]));
          hi = std::max(hi, norm(e[d]));
        }
        if (hi > 0) take(0, hi / lo, i, j, k, true);
        for (int a = 0; a < 3; ++a)
          for (int c = a + 1; c < 3; ++c) {
            if (!dirs[a] || !dirs[c]) continue;
            const real cosine =
                std::min(real(1), std::abs(dot(e[a], e[c])) / (norm(e[a]) * norm(e[c])));
            take(1, 90 - std::acos(cosine) * 180 / std::numbers::pi, i, j, k, true);
          }
        const real v = geo.vol[L.idx(i, j, k)];
        take(3, v, i, j, k, false);
        for (int d = 0; d < 3; ++d) {
          if (!dirs[d] || n0[d] + 1 >= b.cells[d]) continue;
          Index3 m = n0;
          m[d] += 1;
          const real u = geo.vol[L.idx(m)];
          take(2, std::max(v, u) / std::min(v, u), i, j, k, true);
        }
      }
  return w;
}

}  // namespace

GridQuality grid_quality(const Grid& g, const std::vector<const BlockGeometry*>& geos) {
  SG_ASSERT(geos.size() == g.blocks.size());
  // Per block where its geometry is (a distributed run: the rank's own blocks), gathered, then
  // combined in block order, so the worst cell named is the serial run's.
  std::vector<BlockWorst> mine;
  for (std::size_t ib = 0; ib < g.blocks.size(); ++ib)
    if (!geos[ib]->vol.empty()) mine.push_back(block_worst(g.blocks[ib], *geos[ib], long(ib)));
  std::vector<BlockWorst> all = par::allgather(mine);
  std::sort(all.begin(), all.end(),
            [](const BlockWorst& a, const BlockWorst& b) { return a.block < b.block; });
  GridQuality q;
  GridQuality::Worst* fig[4] = {&q.max_aspect_ratio, &q.max_skew_deg, &q.max_volume_ratio,
                                &q.min_volume};
  const BlockWorst start;
  for (int f = 0; f < 4; ++f) fig[f]->value = start.value[f];
  for (const BlockWorst& w : all)
    for (int f = 0; f < 4; ++f)
      if (f == 3 ? w.value[f] < fig[f]->value : w.value[f] > fig[f]->value) {
        const Block& b = g.blocks[w.block];
        *fig[f] = {w.value[f], cell_name(b, w.cell[f][0], w.cell[f][1], w.cell[f][2])};
      }
  return q;
}

}  // namespace sg
