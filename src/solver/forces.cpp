#include "solver/forces.hpp"

#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "par/reduce.hpp"
#include "solver/wall_taylor.hpp"

namespace sg {

namespace {

// Calls f(dF, S, w, centre, patch) for every face of wall patch ip: dF the load on the body, S
// the face area vector into the fluid (the grid face, or on a transpiration wall the displaced
// normal on the mean face area, docs/theory.md §7), w the first interior cell's state, whose
// pressure the loads take (they need no fill_ghosts before them, and a state just restored from
// a checkpoint gives the same loads). dF = −(p − p∞) S, or on the second-order wall the momentum
// balance (T.11, §7b).
template <class F>
void each_face(const Level& lv, int ip, const FlowParams& fp, F&& f) {
  const Gas& gas = fp.gas;
  const BoundaryFaces& bf = lv.boundaries[ip];
  const BoundaryMotion& mo = lv.motion[ip];
  const FlowBlock& b = lv.blocks[bf.view.block];
  const FaceView& v = bf.view;
  const int d = side_dir(v.side);
  for (int m = 0; m < v.nm; ++m)
    for (int l = 0; l < v.nl; ++l) {
      const int fi = l + v.nl * m;
      const Vec3 S0 = v.sign * b.geo.face(d, v.face(l, m));
      const Vec3 S = mo.normal.empty() ? S0 : norm(S0) * mo.normal[fi];
      const State& w = b.W.at(v.interior(l, m, 1));
      const real p = pressure(w, gas);
      Vec3 dF = -(p - fp.inf.p) * S;
      if (!mo.disp.empty()) {
        // Second-order transpiration (T.11): the momentum balance of the layer between the
        // mean and the displaced wall, on the mean face. qf is the face velocity of the
        // ghost (T.10); the mass flux through the mean face relative to the wall,
        // ρ (qf − q_b)·S0, drops q_b·(S0 − |S0| n′), which is O(|d|²).
        const Vec3 n = mo.normal[fi];
        const real vb = bc::displaced_wall_vbn(mo.vbn[fi], n, wall_taylor(b, v, l, m, mo.disp[fi]));
        const Vec3 q1 = (1 / w.density()) * w.momentum();
        const Vec3 qf = q1 - (dot(q1, n) - vb) * n;
        const real flux = w.density() * (norm(S0) * (vb - mo.vbn[fi]) + dot(qf, S0 - norm(S0) * n));
        dF = -(p - fp.inf.p) * S0 - flux * qf;
      }
      f(dF, S, w, bf.centre[fi], bf.name);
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

// Per wall face, in the order of the wall patches: item(dF, S, w, centre) gathered from the
// ranks that own the patches.
template <class T, class F>
std::vector<T> gather_wall_faces(const Level& lv, const FlowParams& fp, F&& item) {
  const std::vector<int> walls = wall_patches(lv);
  return par::gather_parts<T>(
      int(walls.size()), [&](int w) { return lv.patch_owner(walls[w]); },
      [&](int w) {
        std::vector<T> out;
        each_face(lv, walls[w], fp, [&](Vec3 dF, Vec3 S, const State& s, Vec3 x, auto&) {
          out.push_back(item(dF, S, s, x));
        });
        return out;
      });
}

struct Load {
  Vec3 force{}, moment{};
};

}  // namespace

Forces integrate_forces(const Level& lv, const FlowParams& fp, const ReferenceValues& ref) {
  // Per wall patch, then over the patches in order (par/reduce.hpp).
  const std::vector<int> walls = wall_patches(lv);
  const Load load = par::reduce_parts(
      int(walls.size()), [&](int w) { return lv.patch_owner(walls[w]); }, Load{},
      [&](int w) {
        Load l;
        each_face(lv, walls[w], fp, [&](Vec3 dF, Vec3, const State&, Vec3 x, auto&) {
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
      int(walls.size()), [&](int w) { return lv.patch_owner(walls[w]); },
      std::vector<real>(phi.size(), 0.0),
      [&](int w) {
        std::vector<real> Q(phi.size(), 0.0);
        std::size_t f = first[w];
        each_face(lv, walls[w], fp, [&](Vec3 dF, Vec3, const State&, Vec3, auto&) {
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
  return gather_wall_faces<WallFaceLoad>(lv, fp, [](Vec3 dF, Vec3 S, const State&, Vec3) {
    return WallFaceLoad{dF, norm(S)};
  });
}

std::vector<SurfacePoint> wall_surface(const Level& lv, const FlowParams& fp) {
  struct Point {
    Vec3 x, normal;
    real cp, entropy;
  };
  const std::vector<Point> pts =
      gather_wall_faces<Point>(lv, fp, [&](Vec3, Vec3 S, const State& w, Vec3 x) {
        const real p = pressure(w, fp.gas);
        return Point{x, (1 / norm(S)) * S, pressure_coefficient(p, fp.inf),
                     entropy_error(p, w.density(), fp)};
      });
  // The patch names are every rank's (the boundaries are).
  std::vector<SurfacePoint> out;
  out.reserve(pts.size());
  for (int ip : wall_patches(lv))
    for (int f = 0; f < lv.boundaries[ip].view.count(); ++f) {
      const Point& q = pts[out.size()];
      out.push_back({q.x, q.normal, q.cp, lv.boundaries[ip].name, q.entropy});
    }
  return out;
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
