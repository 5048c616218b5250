// Built-in wing C-H grid generator: topology, positive closed cells, free-stream preservation
// through the wake cut and the tip sheet, bit-identical cut nodes, the sections, the tip closure,
// multigrid levels, far-field distances and named errors for bad specs.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "../support/wing.hpp"
#include "core/error.hpp"
#include "gridgen/naca.hpp"
#include "gridgen/wing.hpp"
#include "mesh/metrics.hpp"
#include "solver/multigrid.hpp"
#include "solver/operator.hpp"

namespace {

using namespace sg;
using namespace sg::gridgen;

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

// The default (AGARD 445.6) grid, generated once for the whole file.
const Grid& default_grid() {
  static const Grid g = make_wing_grid(WingSpec{});
  return g;
}

// The default grid with the far field's spanwise nodes relaxed (WingSpec::span_relax).
const Grid& relaxed_grid() {
  static const Grid g = [] {
    WingSpec s;
    s.span_relax = true;
    return make_wing_grid(s);
  }();
  return g;
}

// A small grid for the operator tests (fewer cells, same topology).
WingSpec small_spec() {
  return sg::testing::small_wing();
}

const Connection* find_connection(const Grid& g, const std::string& name) {
  for (const auto& c : g.connections)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace

TEST(WingGrid, DefaultSizesAndTopologyValidate) {
  const Grid& g = default_grid();
  ASSERT_EQ(g.blocks.size(), 1u);
  const WingLayout l = wing_layout(WingSpec{});
  EXPECT_EQ(g.blocks[0].cells, (Index3{96, 24, 28}));
  EXPECT_EQ(l.k_tip, 16);
  EXPECT_EQ(l.k_close, 20);
  EXPECT_NO_THROW(validate_topology(g, "wing"));
  int wall = 0, sym = 0, far = 0;
  for (const auto& p : g.patches) {
    if (p.type == BcType::Wall) {
      ++wall;
      EXPECT_EQ(p.name, "wing");
      EXPECT_EQ(p.range.side(g.blocks[0]), Side::JMin);
    }
    if (p.type == BcType::Symmetry) {
      ++sym;
      EXPECT_EQ(p.name, "symmetry");
      EXPECT_EQ(p.range.side(g.blocks[0]), Side::KMin);
    }
    if (p.type == BcType::Farfield) ++far;
  }
  EXPECT_EQ(wall, 1);
  EXPECT_EQ(sym, 1);
  EXPECT_EQ(far, 4);  // jmax, imin, imax, kmax
  ASSERT_NE(find_connection(g, "wake_cut"), nullptr);
  ASSERT_NE(find_connection(g, "tip_sheet"), nullptr);
  EXPECT_EQ(g.connections.size(), 4u);  // both sides of each
}

TEST(WingGrid, RefinedLevelsValidateAndAllowThreeMultigridLevels) {
  const Index3 expected[3] = {{96, 24, 28}, {144, 36, 44}, {192, 48, 56}};
  for (int r = 0; r < 3; ++r) {
    WingSpec s;
    s.refinement = r;
    const Grid g = r == 0 ? default_grid() : make_wing_grid(s);
    EXPECT_EQ(g.blocks[0].cells, expected[r]) << "refinement " << r;
    EXPECT_NO_THROW(validate_topology(g, "wing"));
    std::string why;
    EXPECT_GE(max_multigrid_levels(g, &why), 3) << "refinement " << r << ": " << why;
    const WingGridQuality q = measure_wing_grid(g, s);
    EXPECT_GT(q.min_volume, 0);
    // The j lines lie in the planes z = const: at the swept leading edge they meet the wall at
    // 90° − Λ_le (43.3° here), and nowhere at less.
    const double le_sweep = std::atan(wing_layout(s).tip_le_x / s.semispan) * 180 / M_PI;
    EXPECT_GT(q.min_wall_angle_deg, 90 - le_sweep - 0.5) << "refinement " << r;
    // 12.2 at refinement 0 since the tip closes within the semispan over four cells of the tip
    // spacing (below 12 when it closed over growing cells beyond the tip).
    EXPECT_LT(q.max_face_area_ratio, 13) << "refinement " << r;
    EXPECT_LT(q.max_volume_ratio, 10) << "refinement " << r;
    EXPECT_NEAR(q.tip_spacing, wing_layout(s).tip_spacing, 1e-12);
  }
  // The two finest levels of the family, by their layout only (millions of cells): ×3 and ×4
  // per direction, and still three multigrid levels.
  const Index3 finer[2] = {{288, 72, 84}, {384, 96, 112}};
  for (int r = 3; r <= 4; ++r) {
    WingSpec s;
    s.refinement = r;
    const WingLayout l = wing_layout(s);
    EXPECT_EQ((Index3{l.ni, l.nj, l.nk}), finer[r - 3]) << "refinement " << r;
    for (int n : {l.ni, l.nj, l.nk}) EXPECT_EQ(n % 4, 0) << "refinement " << r;
  }
}

TEST(WingGrid, CellVolumesPositiveAndMetricsClosed) {
  const Grid& g = default_grid();
  const BlockGeometry geo = compute_geometry(g.blocks[0], "wing");  // throws on a bad cell
  const Layout& L = geo.lay;
  real vmin = 1e300;
  for (int k = 0; k < L.n.k; ++k)
    for (int j = 0; j < L.n.j; ++j)
      for (int i = 0; i < L.n.i; ++i) vmin = std::min(vmin, geo.vol[L.idx(i, j, k)]);
  EXPECT_GT(vmin, 0);
  EXPECT_LT(max_closure_error(geo), 1e-12);
  const WingGridQuality q = measure_wing_grid(g, WingSpec{});
  EXPECT_NEAR(q.min_volume, vmin, 1e-9 * vmin);
}

TEST(WingGrid, CutAndSheetNodesCoincideBitForBit) {
  for (const Grid* g : {&default_grid(), &relaxed_grid()}) {
    const Block& b = g->blocks[0];
    int checked = 0;
    for (const auto& c : g->connections) {
      EXPECT_EQ(c.transform, (std::array<int, 3>{-1, -2, 3}));
      const Index3 lo = c.range_a.begin, hi = c.range_a.end;
      for (int k = std::min(lo.k, hi.k); k <= std::max(lo.k, hi.k); ++k)
        for (int i = std::min(lo.i, hi.i); i <= std::max(lo.i, hi.i); ++i) {
          const Index3 m = map_node(c, {i, 0, k});
          EXPECT_EQ(m.i, b.cells.i - i);
          const Vec3 p = b.node(i, 0, k), q = b.node(m.i, m.j, m.k);
          for (int d = 0; d < 3; ++d) ASSERT_EQ(bits(p[d]), bits(q[d])) << c.name << " " << i;
          ++checked;
        }
    }
    EXPECT_GT(checked, 0);
  }
}

TEST(WingGrid, SectionsAreTheNacaSectionScaledByTheLocalChord) {
  const WingSpec s;
  const WingLayout l = wing_layout(s);
  const Block& b = default_grid().blocks[0];
  for (int k : {0, l.k_tip / 2, l.k_tip}) {
    const double z = b.node(0, 0, k).z;
    const double t = z / s.semispan;
    const double x_le = l.tip_le_x * t, chord = s.root_chord + (s.tip_chord - s.root_chord) * t;
    double worst = 0, x_min = 1e300, x_max = -1e300;
    for (int i = l.te_lower; i <= l.te_upper; ++i) {
      const Vec3 p = b.node(i, 0, k);
      EXPECT_EQ(p.z, z);
      const double xc = (p.x - x_le) / chord;
      x_min = std::min(x_min, xc);
      x_max = std::max(x_max, xc);
      // Not at the nose: y_t ~ √x there, so the round-off of xc ≈ 0 alone gives ~1e-9.
      const double yt = naca_half_thickness(s.section, true, xc);
      if (i != l.i_le) worst = std::max(worst, std::abs(std::abs(p.y) / chord - yt));
      if (i != l.i_le && i != l.te_lower && i != l.te_upper) {
        EXPECT_EQ(p.y > 0, i > l.i_le) << i;  // lower surface first
      }
    }
    EXPECT_LT(worst, 1e-12) << "k = " << k;
    EXPECT_NEAR(x_min, 0.0, 1e-14);
    EXPECT_NEAR(x_max, 1.0, 1e-14);
  }
  EXPECT_EQ(b.node(l.i_le, 0, 0).x, 0.0);  // root leading edge at the origin
  EXPECT_NEAR(b.node(l.te_lower, 0, 0).x, s.root_chord, 1e-15);
  EXPECT_NEAR(l.tip_le_x, 0.8096, 1e-4);             // AGARD 445.6: 45° at c/4
  EXPECT_EQ(b.node(0, 0, l.k_close).z, s.semispan);  // the closed tip ends the planform
  EXPECT_EQ(b.node(0, 0, 0).z, 0.0);
}

TEST(WingGrid, TipClosesSmoothlyToZeroThickness) {
  const WingSpec s;
  const WingLayout l = wing_layout(s);
  const Block& b = default_grid().blocks[0];
  auto thickness = [&](int k) {
    double t = 0;
    for (int i = l.te_lower; i <= l.i_le; ++i)
      t = std::max(t, b.node(l.ni - i, 0, k).y - b.node(i, 0, k).y);
    return t;
  };
  const double t_tip = thickness(l.k_tip);
  EXPECT_NEAR(t_tip, 0.04 * s.tip_chord, 0.002 * s.tip_chord);  // 65A004
  for (int k = l.k_tip + 1; k <= l.k_close; ++k) EXPECT_LT(thickness(k), thickness(k - 1));
  for (int k = l.k_close; k <= l.nk; ++k) EXPECT_EQ(thickness(k), 0.0);
  // The sheet is the tip chord line beyond the closure.
  for (int k = l.k_close; k <= l.nk; ++k) {
    EXPECT_NEAR(b.node(l.i_le, 0, k).x, l.tip_le_x, 1e-12);
    EXPECT_NEAR(b.node(l.te_lower, 0, k).x, l.tip_le_x + s.tip_chord, 1e-12);
  }
  // Tip clustering: the last wing cell and the first closure cell have the tip spacing; the
  // outboard cells grow geometrically.
  const WingGridQuality q = measure_wing_grid(default_grid(), s);
  EXPECT_NEAR(q.tip_spacing, 0.25 * s.semispan / s.n_span, 1e-3 * q.tip_spacing);
  EXPECT_NEAR(b.node(0, 0, l.k_tip + 1).z - b.node(0, 0, l.k_tip).z, l.tip_spacing, 1e-12);
  EXPECT_GT(q.outboard_ratio, 1.2);
  EXPECT_LT(q.outboard_ratio, 2.0);
}

TEST(WingGrid, SpanwiseCellsReportedAndEvenedOutByMoreCells) {
  // The stretching to a tip cell of ¼ semispan / n_span makes mid-span cells larger than the
  // mean; more wing cells with the same tip cell make them smaller and the growth gentler.
  WingSpec s;
  s.smoothing_iterations = 0;
  s.n_span = 12;
  const WingLayout l = wing_layout(s);
  const Grid g = make_wing_grid(s);
  const WingGridQuality q = measure_wing_grid(g, s);
  const Block& b = g.blocks[0];
  const double mean = b.node(l.i_le, 0, l.k_tip).z / l.n_span;
  EXPECT_GT(q.largest_span_cell, 1.4 * mean);
  EXPECT_GT(q.max_span_growth, 1.25);
  for (int k = 0; k < l.k_tip; ++k)
    EXPECT_LE(b.node(l.i_le, 0, k + 1).z - b.node(l.i_le, 0, k).z, q.largest_span_cell);
  WingSpec f = s;
  f.n_span = 28;
  f.tip_spacing = 0.25 * s.semispan / s.n_span;
  const WingGridQuality qf = measure_wing_grid(make_wing_grid(f), f);
  EXPECT_NEAR(qf.tip_spacing, q.tip_spacing, 1e-12);
  EXPECT_LT(qf.largest_span_cell, 0.5 * q.largest_span_cell);
  EXPECT_LT(qf.max_span_growth, 1.1);
  EXPECT_GE(qf.max_span_growth, 1.0);
}

// span_relax keeps every node within a quarter of the far-field distance of the wing (the wing,
// the closure, the sheet, the near wake) bit for bit, keeps the root and the outboard far field
// planes, and leaves no spanwise cell on the section's far-field faces thinner than the mean
// spanwise cell by more than 10 % (the unrelaxed grid carries the tip cell, 0.0159 m, out to them:
// cells flat under in-plane sizes of metres, where a multigrid mode grew on refinement 4;
// docs/performance.md).
TEST(WingGrid, SpanRelaxThickensTheFarFieldCellsAndKeepsTheWing) {
  const WingSpec s;
  const WingLayout l = wing_layout(s);
  const Block &a = default_grid().blocks[0], &b = relaxed_grid().blocks[0];
  int kept = 0, far = 0;
  for (int k = 0; k <= l.nk; ++k)
    for (int j = 0; j <= l.nj; ++j)
      for (int i = 0; i <= l.ni; ++i) {
        const Vec3 p = a.node(i, j, k), q = b.node(i, j, k);
        ASSERT_EQ(bits(p.x), bits(q.x));
        ASSERT_EQ(bits(p.y), bits(q.y));
        const double px = p.x / s.root_chord, py = p.y / s.root_chord;
        const double d = std::hypot(px < 0 ? px : std::max(px - 1, 0.0), py);  // approximate
        if (d < 0.2 * s.farfield) {
          ASSERT_EQ(bits(p.z), bits(q.z)) << i << " " << j << " " << k;
          ++kept;
        }
        if (k == 0) {
          EXPECT_EQ(q.z, 0.0);
        }
        if (k == l.nk) {
          EXPECT_EQ(bits(q.z), bits(p.z));
        }
      }
  const double mean = a.node(0, 0, l.nk).z / l.nk;
  for (int k = 0; k < l.nk; ++k)
    for (int j = 0; j <= l.nj; ++j)
      for (int i = 0; i <= l.ni; ++i)
        if (i == 0 || i == l.ni || j == l.nj) {
          EXPECT_GE(b.node(i, j, k + 1).z - b.node(i, j, k).z, 0.9 * mean) << i << " " << j;
          ++far;
        }
  EXPECT_LT(a.node(0, l.nj, l.k_close).z - a.node(0, l.nj, l.k_close - 1).z, 0.1 * mean);
  EXPECT_GT(kept, 0);
  EXPECT_GT(far, 0);
  const WingGridQuality q = measure_wing_grid(relaxed_grid(), s);
  EXPECT_GT(q.min_volume, 0);
  EXPECT_EQ(q.tip_spacing, measure_wing_grid(default_grid(), s).tip_spacing);
}

TEST(WingGrid, FarFieldAtLeastTenRootChordsAway) {
  const WingSpec s;
  const Grid& g = default_grid();
  const Block& b = g.blocks[0];
  const WingLayout l = wing_layout(s);
  double worst = 1e300;
  for (const auto& p : g.patches) {
    if (p.type != BcType::Farfield) continue;
    for (int k = p.range.begin.k; k <= p.range.end.k; ++k)
      for (int j = p.range.begin.j; j <= p.range.end.j; ++j)
        for (int i = p.range.begin.i; i <= p.range.end.i; ++i) {
          const Vec3 x = b.node(i, j, k);
          for (int kw = 0; kw <= l.k_close; kw += 2)
            for (int iw = l.te_lower; iw <= l.te_upper; iw += 2)
              worst = std::min(worst, norm(x - b.node(iw, 0, kw)));
        }
  }
  EXPECT_GE(worst, 10 * s.root_chord * (1 - 1e-12));
}

// Uniform flow with every wall turned into far field (a uniform state does not satisfy the slip
// condition): the residual vanishes to round-off only if the metrics close and every ghost cell
// the fluxes read is filled, across the wake cut at every k and across the tip sheet. The ghosts
// are spoiled first, so a ghost no connection fills shows up.
TEST(WingGrid, FreeStreamPreservedThroughWakeCutAndTipSheet) {
  Grid g = make_wing_grid(small_spec());
  for (auto& p : g.patches)
    if (p.type == BcType::Wall) p.type = BcType::Farfield;
  for (auto kind : {DissipationParams::Kind::Scalar, DissipationParams::Kind::Matrix}) {
    FlowParams fp;
    fp.inf = freestream(0.96, 3.0, 0.0, fp.gas);  // in the plane of the symmetry plane
    fp.diss.kind = kind;
    Level lv = make_fine_level(g, "wing", fp.inf, fp.gas);
    FlowBlock& b = lv.blocks[0];
    const Layout& L = b.lay();
    std::vector<bool> interior(L.size, false);
    for (int k = 0; k < L.n.k; ++k)
      for (int j = 0; j < L.n.j; ++j)
        for (int i = 0; i < L.n.i; ++i) interior[L.idx(i, j, k)] = true;
    for (long c = 0; c < L.size; ++c)
      if (!interior[c]) b.W.c[0][c] = 7.0;  // spoiled ghost
    evaluate(lv, fp);
    real worst = 0;
    for (int k = 0; k < L.n.k; ++k)
      for (int j = 0; j < L.n.j; ++j)
        for (int i = 0; i < L.n.i; ++i) {
          const long c = L.idx(i, j, k);
          real area = 0;  // Σ |S| over the six faces: the scale of the fluxes' round-off
          for (int d = 0; d < 3; ++d)
            area += norm(b.geo.face(d, c)) + norm(b.geo.face(d, c + L.stride(d)));
          for (int q = 0; q < NVAR; ++q)
            worst = std::max(worst, std::abs(lv.op[0].Rc.c[q][c] - lv.op[0].Rd.c[q][c]) / area);
        }
    EXPECT_LE(worst, 1e-12);
  }
}

// Every ghost cell of a connection is filled from the interior cell on the other side of the
// cut or sheet: its centre lies beyond the face (against the inward normal), at about the
// distance of the mirror of the interior cell at the same depth.
TEST(WingGrid, ConnectionGhostsAreTheCellsAcrossTheCut) {
  const WingSpec spec = small_spec();
  const Grid g = make_wing_grid(spec);
  const WingLayout l = wing_layout(spec);
  FlowParams fp;
  fp.inf = freestream(0.96, 0.0, 0.0, fp.gas);
  // Multigrid levels: the k-restricted tip sheet must coarsen with the rest.
  Multigrid mg(g, "wing", fp, RkParams{}, {3, 2});
  for (int lev = 0; lev < 3; ++lev) {
    const Level& lv = mg.level(lev);
    const FlowBlock& b = lv.blocks[0];
    const Layout& L = b.lay();
    const int r = 1 << lev;
    ASSERT_EQ(lv.halo.copies.size(), 4u);
    std::size_t sheet_ghosts = 0;
    for (std::size_t n = 0; n < lv.halo.copies.size(); ++n) {
      const par::HaloCopy& cc = lv.halo.copies[n];
      const Connection& cn = lv.topology[n];
      const long cells_along =
          long(cn.range_a.end.i - cn.range_a.begin.i) * (cn.range_a.end.k - cn.range_a.begin.k);
      EXPECT_EQ(long(cc.dst.size()), NG * std::abs(cells_along)) << cn.name;
      if (cn.name == "tip_sheet") {
        sheet_ghosts += cc.dst.size();
        EXPECT_EQ(cn.range_a.begin.k, l.k_close / r);
      }
      for (std::size_t q = 0; q < cc.dst.size(); ++q) {
        const Index3 ga = L.cell(cc.dst[q]), sb = L.cell(cc.src[q]);
        ASSERT_LT(ga.j, 0);
        // The source is the cell at depth −ga.j on the other side: i mirrored, same k.
        EXPECT_EQ(sb.i, L.n.i - 1 - ga.i);
        EXPECT_EQ(sb.j, -ga.j - 1);
        EXPECT_EQ(sb.k, ga.k);
        const Vec3 cs = b.geo.centre[b.interior_index(sb.i, sb.j, sb.k)];
        const Vec3 ci = b.geo.centre[b.interior_index(ga.i, -ga.j - 1, ga.k)];
        const Vec3 S = b.geo.face(1, L.idx(ga.i, 0, ga.k));  // along +j: into the block
        const Vec3 f = 0.5 * (cs + ci);
        EXPECT_LT(dot(cs - f, S), 0) << cn.name;
        EXPECT_GT(dot(ci - f, S), 0) << cn.name;
      }
    }
    EXPECT_EQ(sheet_ghosts,
              std::size_t(2 * NG * (l.i_le - l.te_lower) / r * (l.nk - l.k_close) / r));
  }
}

TEST(WingGrid, GeneratedTwiceBitIdentical) {
  const Grid a = make_wing_grid(small_spec()), b = make_wing_grid(small_spec());
  ASSERT_EQ(a.blocks[0].nodes.size(), b.blocks[0].nodes.size());
  for (std::size_t n = 0; n < a.blocks[0].nodes.size(); ++n)
    for (int d = 0; d < 3; ++d)
      ASSERT_EQ(bits(a.blocks[0].nodes[n][d]), bits(b.blocks[0].nodes[n][d]));
}

TEST(WingGrid, BadSpecsGiveNamedErrors) {
  auto expect_error = [](const std::string& field, auto&& change) {
    WingSpec s;
    change(s);
    try {
      validate(s);
      FAIL() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("WingSpec." + field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
    }
    EXPECT_THROW(make_wing_grid(s), InputError) << field;
  };
  expect_error("section", [](WingSpec& s) { s.section = "2412"; });  // cambered
  expect_error("section", [](WingSpec& s) { s.section = "65A099"; });
  expect_error("root_chord", [](WingSpec& s) { s.root_chord = 0; });
  expect_error("tip_chord", [](WingSpec& s) { s.tip_chord = 0.6; });
  expect_error("tip_chord", [](WingSpec& s) { s.tip_chord = -1; });
  expect_error("semispan", [](WingSpec& s) { s.semispan = NAN; });
  expect_error("sweep_quarter_chord_deg", [](WingSpec& s) { s.sweep_quarter_chord_deg = 80; });
  expect_error("tip_le_x", [](WingSpec& s) { s.tip_le_x = 100.0; });
  expect_error("refinement", [](WingSpec& s) { s.refinement = 5; });
  expect_error("n_chord", [](WingSpec& s) { s.n_chord = 63; });
  expect_error("n_wake", [](WingSpec& s) { s.n_wake = 1; });
  expect_error("n_normal", [](WingSpec& s) { s.n_normal = 2; });
  expect_error("n_span", [](WingSpec& s) { s.n_span = 1; });
  expect_error("n_tip_closure", [](WingSpec& s) { s.n_tip_closure = 0; });
  expect_error("n_outboard", [](WingSpec& s) { s.n_outboard = 0; });
  expect_error("farfield", [](WingSpec& s) { s.farfield = 10; });
  expect_error("span_farfield", [](WingSpec& s) { s.span_farfield = 5; });
  expect_error("wall_spacing", [](WingSpec& s) { s.wall_spacing = -1e-3; });
  expect_error("tip_spacing", [](WingSpec& s) { s.tip_spacing = 0.5; });
  expect_error("smoothing_iterations", [](WingSpec& s) { s.smoothing_iterations = -1; });
}
