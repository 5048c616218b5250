#include "solver/forces.hpp"

#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "par/reduce.hpp"
#include "solver/wall_taylor.hpp"

namespace sg {

namespace {

// Calls f(S, p, centre, patch) for every face of wall patch ip: S the face area vector into the
// fluid (the grid face, or on a transpiration wall the displaced normal on the mean face area,
// docs/theory.md §7), p the first interior cell's pressure (with the second-order wall carried to
// the displaced wall, §7b), from its state (the loads need no fill_ghosts before them, and a
// state just restored from a checkpoint gives the same loads).
template <class F>
void each_face(const Level& lv, int ip, const Gas& gas, F&& f) {
  const BoundaryFaces& bf = lv.boundaries[ip];
  const BoundaryMotion& mo = lv.motion[ip];
  const FlowBlock& b = lv.blocks[bf.view.block];
  const FaceView& v = bf.view;
  const int d = side_dir(v.side);
  for (int m = 0; m < v.nm; ++m)
    for (int l = 0; l < v.nl; ++l) {
      const int fi = l + v.nl * m;
      Vec3 S = mo.normal.empty() ? v.sign * b.geo.face(d, v.face(l, m))
                                 : norm(b.geo.face(d, v.face(l, m))) * mo.normal[fi];
      real p = pressure(b.W.at(v.interior(l, m, 1)), gas);
      if (!mo.disp.empty()) {
        // Second-order transpiration: the pressure at the displaced wall, p(P0) + d·∇p, on
        // the displaced face, |S'| n' (T.11).
        p += wall_taylor(b, v, l, m, mo.disp[fi], gas).p;
        S = mo.displaced_area[fi] * mo.normal[fi];
      }
      f(S, p, bf.centre[fi], bf.name);
    }
}

// The wall patches of a level (indices into lv.boundaries), in order: the parts of the loads'
// reductions, and the order of the wall faces in every per-face list.
std::vector<int> wall_patches(const Level& lv) {
  std::vector<int> w;
  for (std::size_t p = 0; p < lv.boundaries.size(); ++p)
    if (lv.boundaries[p].type == BcType::Wall) w.push_back(int(p));
  return w;
}

template <class F>
void each_wall_face(const Level& lv, const Gas& gas, F&& f) {
  for (int p : wall_patches(lv)) each_face(lv, p, gas, f);
}

struct Load {
  Vec3 force{}, moment{};
};

}  // namespace

Forces integrate_forces(const Level& lv, const FlowParams& fp, const ReferenceValues& ref) {
  // Per wall patch, then over the patches in order (par/reduce.hpp).
  const std::vector<int> walls = wall_patches(lv);
  const Load load = par::reduce_parts(
      int(walls.size()), Load{},
      [&](int w) {
        Load l;
        each_face(lv, walls[w], fp.gas, [&](Vec3 S, real p, Vec3 x, auto&) {
          const Vec3 dF = -(p - fp.inf.p) * S;
          l.force += dF;
          l.moment += cross(x - ref.moment_point, dF);
        });
        return l;
      },
      [](Load& t, const Load& l) {
        t.force += l.force;
        t.moment += l.moment;
      });
  Forces f;
  f.force = load.force;
  f.moment = load.moment;
  const real q = 0.5 * fp.inf.rho * dot(fp.inf.q, fp.inf.q);
  const Vec3 e = (1 / norm(fp.inf.q)) * fp.inf.q;                     // drag direction
  const Vec3 lift = (1 / std::hypot(e.x, e.y)) * Vec3{-e.y, e.x, 0};  // normal to it in x–y
  f.CD = dot(f.force, e) / (q * ref.area);
  f.CL = dot(f.force, lift) / (q * ref.area);
  f.CY = f.force.z / (q * ref.area);
  f.CM = -f.moment.z / (q * ref.area * ref.length);
  return f;
}

std::vector<real> generalised_forces(const Level& lv, const FlowParams& fp,
                                     const std::vector<std::vector<Vec3>>& phi) {
  const std::vector<int> walls = wall_patches(lv);
  std::vector<std::size_t> first(walls.size() + 1, 0);  // the patches' first faces in φ
  for (std::size_t w = 0; w < walls.size(); ++w)
    first[w + 1] = first[w] + std::size_t(lv.boundaries[walls[w]].view.count());
  for (const auto& p : phi)
    if (p.size() != first.back())
      throw std::logic_error("generalised_forces: φ does not cover the wall");
  return par::reduce_parts(
      int(walls.size()), std::vector<real>(phi.size(), 0.0),
      [&](int w) {
        std::vector<real> Q(phi.size(), 0.0);
        std::size_t f = first[w];
        each_face(lv, walls[w], fp.gas, [&](Vec3 S, real p, Vec3, auto&) {
          const Vec3 dF = -(p - fp.inf.p) * S;
          for (std::size_t i = 0; i < phi.size(); ++i) Q[i] += dot(dF, phi[i][f]);
          ++f;
        });
        return Q;
      },
      [](std::vector<real>& t, const std::vector<real>& q) {
        for (std::size_t i = 0; i < t.size(); ++i) t[i] += q[i];
      });
}

std::vector<WallFaceLoad> wall_face_loads(const Level& lv, const FlowParams& fp) {
  std::vector<WallFaceLoad> loads;
  each_wall_face(lv, fp.gas, [&](Vec3 S, real p, Vec3, const std::string&) {
    loads.push_back({-(p - fp.inf.p) * S, norm(S)});
  });
  return loads;
}

std::vector<SurfacePoint> wall_surface(const Level& lv, const FlowParams& fp) {
  std::vector<SurfacePoint> pts;
  each_wall_face(lv, fp.gas, [&](Vec3 S, real p, Vec3 x, const std::string& name) {
    pts.push_back({x, (1 / norm(S)) * S, pressure_coefficient(p, fp.inf), name});
  });
  return pts;
}

std::vector<Vec3> wall_face_centres(const Level& lv) {
  std::vector<Vec3> x;
  for (const auto& bf : lv.boundaries)
    if (bf.type == BcType::Wall) {
      SG_ASSERT(bf.centre.size() == std::size_t(bf.view.nl) * bf.view.nm);
      x.insert(x.end(), bf.centre.begin(), bf.centre.end());
    }
  return x;
}

}  // namespace sg
