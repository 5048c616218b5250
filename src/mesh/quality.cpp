#include "mesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "mesh/metrics.hpp"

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

GridQuality grid_quality(const Grid& g, const std::vector<const BlockGeometry*>& geos) {
  SG_ASSERT(geos.size() == g.blocks.size());
  GridQuality q;
  q.min_volume.value = std::numeric_limits<real>::infinity();
  q.max_aspect_ratio.value = q.max_volume_ratio.value = 1;
  for (std::size_t ib = 0; ib < g.blocks.size(); ++ib) {
    const Block& b = g.blocks[ib];
    const BlockGeometry& geo = *geos[ib];
    const Layout& L = geo.lay;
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
          if (hi > 0 && hi / lo > q.max_aspect_ratio.value)
            q.max_aspect_ratio = {hi / lo, cell_name(b, i, j, k)};
          for (int a = 0; a < 3; ++a)
            for (int c = a + 1; c < 3; ++c) {
              if (!dirs[a] || !dirs[c]) continue;
              const real cosine =
                  std::min(real(1), std::abs(dot(e[a], e[c])) / (norm(e[a]) * norm(e[c])));
              const real skew = 90 - std::acos(cosine) * 180 / std::numbers::pi;
              if (skew > q.max_skew_deg.value) q.max_skew_deg = {skew, cell_name(b, i, j, k)};
            }
          const real v = geo.vol[L.idx(i, j, k)];
          if (v < q.min_volume.value) q.min_volume = {v, cell_name(b, i, j, k)};
          for (int d = 0; d < 3; ++d) {
            if (!dirs[d] || n0[d] + 1 >= b.cells[d]) continue;
            Index3 m = n0;
            m[d] += 1;
            const real w = geo.vol[L.idx(m)];
            const real r = std::max(v, w) / std::min(v, w);
            if (r > q.max_volume_ratio.value) q.max_volume_ratio = {r, cell_name(b, i, j, k)};
          }
        }
  }
  return q;
}

}  // namespace sg
