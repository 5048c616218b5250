// The wall motion in isolation (DESIGN.md §4): for a rigid pitch and plunge, the transpiration
// wall's displaced face areas, normal body velocities and face centres against the analytic
// rotation, and what Multigrid::set_wall_motion hands to the coarse levels.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../support/cgrid.hpp"
#include "../support/grids.hpp"
#include "gridgen/airfoil.hpp"
#include "mesh/metrics.hpp"
#include "motion/wall_motion.hpp"
#include "solver/multigrid.hpp"

using namespace sg;
using namespace sg::testing;

namespace {

// Pitch θ about `pivot` (nose up: a rotation by −θ about z) and plunge h, written out:
//   x = R(x0 − p) + p + h ŷ,  ẋ = θ̇ R′(x0 − p) + ḣ ŷ,  R = [c s; −s c],  R′ = dR/dθ.
struct Rigid {
  real th, thd, h, hd;
  Vec3 pivot;
  Vec3 rotate(Vec3 v) const {
    const real c = std::cos(th), s = std::sin(th);
    return {c * v.x + s * v.y, -s * v.x + c * v.y, v.z};
  }
  Vec3 position(Vec3 x0) const { return rotate(x0 - pivot) + pivot + Vec3{0, h, 0}; }
  Vec3 velocity(Vec3 x0) const {
    const real c = std::cos(th), s = std::sin(th);
    const Vec3 r = x0 - pivot;
    return {thd * (-s * r.x + c * r.y), thd * (-c * r.x - s * r.y) + hd, 0};
  }
};

PrescribedMotion pitch_and_plunge() {
  PrescribedMotion m;
  m.omega = 0.8;
  m.pitch_amp = 3 * std::numbers::pi / 180;
  m.pivot = {0.3, 0.02, 0};
  m.plunge_amp = 0.04;
  m.plunge_phase = 0.7;
  return m;
}

constexpr real kT = 0.9;  // θ, θ̇, h and ḣ all non-zero

Rigid analytic(const PrescribedMotion& m, real t) {
  return {m.pitch_amp * std::sin(m.omega * t), m.pitch_amp * m.omega * std::cos(m.omega * t),
          m.plunge_amp * std::sin(m.omega * t + m.plunge_phase),
          m.plunge_amp * m.omega * std::cos(m.omega * t + m.plunge_phase), m.pivot};
}

void expect_near(Vec3 a, Vec3 b, real tol, const std::string& what) {
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(a[d], b[d], tol) << what << " component " << d;
}

}  // namespace

TEST(TranspirationWall, RigidPitchAndPlungeAgainstAnalyticRotation) {
  // On the airfoil C grid: S′ = R S of the undisplaced face (a rotation moves the bilinear face
  // formula exactly), n′ = R n, the centre the moved node average and v_b·n′ the analytic velocity
  // of the face's material centre along n′.
  const Grid g = gridgen::make_airfoil_cgrid(small_cgrid());
  const PrescribedMotion m = pitch_and_plunge();
  const Rigid r = analytic(m, kT);
  const WallArrays w = transpiration_wall(g, m, kT);
  int walls = 0;
  for (std::size_t p = 0; p < g.patches.size(); ++p) {
    const BoundaryPatch& bp = g.patches[p];
    if (bp.type != BcType::Wall) {
      EXPECT_TRUE(w.area[p].empty() && w.vbn[p].empty());
      continue;
    }
    ++walls;
    const Block& b = g.blocks[bp.block];
    const Side side = bp.range.side(b);
    ASSERT_EQ(side, Side::JMin);
    const real sign = side_high(side) ? -1 : 1;
    std::size_t f = 0;
    for (int i = bp.range.begin.i; i < bp.range.end.i; ++i)
      for (int k = bp.range.begin.k; k < bp.range.end.k; ++k, ++f) {
        ASSERT_LT(f, w.area[p].size());
        const Vec3 S0 = face_area(b, 1, {i, 0, k});
        const Vec3 x0 = 0.25 * (b.node(i, 0, k) + b.node(i + 1, 0, k) + b.node(i, 0, k + 1) +
                                b.node(i + 1, 0, k + 1));
        const std::string at = "face " + std::to_string(f);
        expect_near(w.area[p][f], r.rotate(S0), 1e-15, at + " S'");
        expect_near(w.centre[p][f], r.position(x0), 1e-14, at + " centre");
        const Vec3 n = (sign / norm(S0)) * r.rotate(S0);
        EXPECT_NEAR(w.vbn[p][f], dot(r.velocity(x0), n), 1e-14) << at;
      }
    EXPECT_EQ(f, w.area[p].size());
  }
  EXPECT_EQ(walls, 1);
}

TEST(MultigridWallMotion, CoarseLevelsGetRotatedNormals) {
  // On every level of the C grid, the wall normal set from the displaced areas is the rotated
  // normal of that level's own (agglomerated) wall face: Σ R S_f = R Σ S_f.
  const Grid g = gridgen::make_airfoil_cgrid(small_cgrid());
  FlowParams fp;
  Multigrid mg(g, "c", fp, RkParams{}, {3, 2});
  const PrescribedMotion m = pitch_and_plunge();
  const Rigid r = analytic(m, kT);
  const WallArrays w = transpiration_wall(g, m, kT);
  mg.set_wall_motion(w.area, w.vbn, w.centre);
  for (int l = 0; l < mg.levels(); ++l) {
    const Level& lv = mg.level(l);
    for (std::size_t p = 0; p < lv.boundaries.size(); ++p) {
      const BoundaryFaces& bf = lv.boundaries[p];
      const BoundaryMotion& mo = lv.motion[p];
      if (bf.type != BcType::Wall) {
        EXPECT_TRUE(mo.normal.empty());
        continue;
      }
      const FaceView& v = bf.view;
      ASSERT_EQ(int(mo.normal.size()), v.count()) << "level " << l;
      ASSERT_EQ(int(mo.vbn.size()), v.count()) << "level " << l;
      const int d = side_dir(v.side);
      for (int mm = 0; mm < v.nm; ++mm)
        for (int ll = 0; ll < v.nl; ++ll) {
          const Vec3 S = lv.blocks[v.block].geo.face(d, v.face(ll, mm));
          expect_near(mo.normal[ll + v.nl * mm], (v.sign / norm(S)) * r.rotate(S), 1e-14,
                      "level " + std::to_string(l));
        }
    }
  }
}

TEST(MultigridWallMotion, CoarseVelocityIsTheAreaMeanOfTheFineFaces) {
  // A flat channel wall under pitch and plunge: v_b is affine along the wall and n′ constant, so
  // the area-weighted mean over the fine faces of a coarse face is v_b at its midpoint, along n′.
  // The channel of bump_channel with its cells stretched along the wall (the last cell 4 times the
  // first), so that an unweighted mean would differ.
  Grid g = bump_channel(16, 8, 0.0);
  g.blocks[0] = mapped_block({16, 8, 1}, [](real s, real t, real u) {
    return Vec3{-1.5 + 4 * std::expm1(std::log(4.0) * s) / 3, 2 * t, 0.1 * u};
  });
  FlowParams fp;
  Multigrid mg(g, "channel", fp, RkParams{}, {3, 2});
  ASSERT_EQ(mg.levels(), 3);
  const PrescribedMotion m = pitch_and_plunge();
  const Rigid r = analytic(m, kT);
  const WallArrays w = transpiration_wall(g, m, kT);
  mg.set_wall_motion(w.area, w.vbn, w.centre);
  const Block& b = g.blocks[0];
  for (int l = 0; l < mg.levels(); ++l)
    for (std::size_t p = 0; p < g.patches.size(); ++p) {
      if (g.patches[p].type != BcType::Wall) continue;
      const BoundaryFaces& bf = mg.level(l).boundaries[p];
      const Side side = g.patches[p].range.side(b);
      const int j = side_high(side) ? b.cells.j : 0;
      const int ratio = 1 << l;
      const Vec3 n0{0, side_high(side) ? -1.0 : 1.0, 0};
      ASSERT_EQ(bf.view.count(), b.cells.i / ratio);
      for (int c = 0; c < bf.view.count(); ++c) {
        // Face c of this level spans fine nodes c·2^l … (c + 1)·2^l along i, and k = 0 … 1.
        const Vec3 mid = 0.25 * (b.node(c * ratio, j, 0) + b.node((c + 1) * ratio, j, 0) +
                                 b.node(c * ratio, j, 1) + b.node((c + 1) * ratio, j, 1));
        EXPECT_NEAR(mg.level(l).motion[p].vbn[c], dot(r.velocity(mid), r.rotate(n0)), 1e-14)
            << "level " << l << " face " << c;
      }
    }
}
