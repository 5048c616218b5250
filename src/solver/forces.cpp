#include "solver/forces.hpp"

#include <cmath>

namespace sg {

Forces integrate_forces(const Level& lv, const FlowParams& fp, const ReferenceValues& ref) {
  Forces f;
  for (const auto& bf : lv.boundaries) {
    if (bf.type != BcType::Wall) continue;
    const FlowBlock& b = lv.blocks[bf.view.block];
    const FaceView& v = bf.view;
    const int d = side_dir(v.side);
    for (int m = 0; m < v.nm; ++m)
      for (int l = 0; l < v.nl; ++l) {
        // Into the fluid: the grid face, or on a transpiration wall the displaced normal on the
        // mean face area (docs/theory.md).
        const int fi = l + v.nl * m;
        const Vec3 S = bf.normal.empty() ? v.sign * b.geo.face(d, v.face(l, m))
                                         : norm(b.geo.face(d, v.face(l, m))) * bf.normal[fi];
        const Vec3 dF = -(b.p[v.interior(l, m, 1)] - fp.inf.p) * S;
        f.force += dF;
        f.moment += cross(bf.centre[fi] - ref.moment_point, dF);
      }
  }
  const real q = 0.5 * fp.inf.rho * dot(fp.inf.q, fp.inf.q);
  const Vec3 e = (1 / norm(fp.inf.q)) * fp.inf.q;                     // drag direction
  const Vec3 lift = (1 / std::hypot(e.x, e.y)) * Vec3{-e.y, e.x, 0};  // normal to it in x–y
  f.CD = dot(f.force, e) / (q * ref.area);
  f.CL = dot(f.force, lift) / (q * ref.area);
  f.CY = f.force.z / (q * ref.area);
  f.CM = -f.moment.z / (q * ref.area * ref.length);
  return f;
}

std::vector<SurfacePoint> wall_surface(const Level& lv, const FlowParams& fp) {
  std::vector<SurfacePoint> pts;
  for (const auto& bf : lv.boundaries) {
    if (bf.type != BcType::Wall) continue;
    const FlowBlock& b = lv.blocks[bf.view.block];
    const FaceView& v = bf.view;
    const int d = side_dir(v.side);
    for (int m = 0; m < v.nm; ++m)
      for (int l = 0; l < v.nl; ++l) {
        const Vec3 S =
            bf.normal.empty() ? v.sign * b.geo.face(d, v.face(l, m)) : bf.normal[l + v.nl * m];
        pts.push_back({bf.centre[l + v.nl * m], (1 / norm(S)) * S,
                       pressure_coefficient(b.p[v.interior(l, m, 1)], fp.inf), bf.name});
      }
  }
  return pts;
}

}  // namespace sg
