// Built-in airfoil C-grid generator: section geometry, point distributions, grid layout and
// topology, positive volumes, bit-exact symmetry and wake cut, far-field distance, wall spacing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "gridgen/airfoil.hpp"
#include "gridgen/distribution.hpp"

namespace {

using namespace sg;
using namespace sg::gridgen;

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

// Classical 4-digit thickness equation, written out independently of the library.
double naca4_yt(double t, double x) {
  return 5 * t *
         (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x -
          0.1015 * x * x * x * x);
}

CGridSpec spec_of(const std::string& airfoil, bool sharp, int n_airfoil, int n_wake, int n_normal) {
  CGridSpec s;
  s.airfoil = airfoil;
  s.sharp_te = sharp;
  s.n_airfoil = n_airfoil;
  s.n_wake = n_wake;
  s.n_normal = n_normal;
  return s;
}

// Cell volumes of the slab computed here: shoelace area of the k = 0 quadrilateral times the
// extrusion height (the block is an exact extrusion, checked node by node).
std::vector<double> cell_volumes(const Block& b) {
  std::vector<double> v;
  for (int j = 0; j < b.cells.j; ++j)
    for (int i = 0; i < b.cells.i; ++i) {
      const Vec3 p[4] = {b.node(i, j, 0), b.node(i + 1, j, 0), b.node(i + 1, j + 1, 0),
                         b.node(i, j + 1, 0)};
      double a = 0;
      for (int k = 0; k < 4; ++k) a += p[k].x * p[(k + 1) % 4].y - p[(k + 1) % 4].x * p[k].y;
      v.push_back(0.5 * a * (b.node(i, j, 1).z - b.node(i, j, 0).z));
    }
  return v;
}

// Dense polyline of the section (both surfaces), for distances to the wall.
std::vector<Vec3> section_polyline(const CGridSpec& s, int n = 20000) {
  const NacaSection sec = parse_naca(s.airfoil, s.sharp_te);
  std::vector<Vec3> p;
  for (int k = 0; k <= n; ++k) {  // lower surface from the trailing edge to the nose
    const double x = 0.5 * (1 + std::cos(std::numbers::pi * k / n));
    const Point2 q = sec.surface(x, false);
    p.push_back({q.x, q.y, 0});
  }
  for (int k = 1; k <= n; ++k) {  // upper surface back to the trailing edge
    const double x = 0.5 * (1 - std::cos(std::numbers::pi * k / n));
    const Point2 q = sec.surface(x, true);
    p.push_back({q.x, q.y, 0});
  }
  if (!sec.sharp_te) p.push_back(p.front());  // the base closes the polygon
  return p;
}

double distance_to_polyline(Vec3 q, const std::vector<Vec3>& poly) {
  double d = 1e300;
  for (std::size_t k = 0; k + 1 < poly.size(); ++k) {
    const Vec3 a = poly[k], u = poly[k + 1] - poly[k];
    const double t = std::clamp(dot(q - a, u) / dot(u, u), 0.0, 1.0);
    d = std::min(d, norm(q - (a + t * u)));
  }
  return d;
}

// ---- section geometry ------------------------------------------------------------------------

TEST(NacaSection, FourDigitThicknessEquation) {
  // Published NACA 0012 ordinates (Abbott & von Doenhoff, App. I): 4.683 %, 6.002 % at 10 %, 30 %.
  EXPECT_NEAR(naca_half_thickness("0012", false, 0.1), 0.04683, 1e-5);
  EXPECT_NEAR(naca_half_thickness("0012", false, 0.3), 0.06002, 1e-5);
  for (double x : {0.0, 0.0125, 0.05, 0.25, 0.5, 0.8, 1.0})
    EXPECT_NEAR(naca_half_thickness("0012", false, x), naca4_yt(0.12, x), 1e-15) << x;
  EXPECT_NEAR(naca_half_thickness("0012", false, 1.0), 0.00126, 1e-6);  // blunt trailing edge
  // Maximum thickness 12 % near 30 % chord.
  double best = 0, x_best = 0;
  for (int k = 0; k <= 10000; ++k) {
    const double x = k / 10000.0, y = naca_half_thickness("0012", false, x);
    if (y > best) best = y, x_best = x;
  }
  EXPECT_NEAR(2 * best, 0.12, 2e-4);
  EXPECT_NEAR(x_best, 0.30, 0.01);
  EXPECT_NEAR(naca_half_thickness("0024", false, 0.3), 2 * naca_half_thickness("0012", false, 0.3),
              1e-15);
}

TEST(NacaSection, VassbergJamesonSharpTrailingEdge) {
  const double c0 = naca4_closing_chord();
  EXPECT_NEAR(c0, 1.008930411365, 1e-11);  // Vassberg & Jameson 2010
  EXPECT_NEAR(naca4_yt(0.12, c0), 0.0, 1e-15);
  EXPECT_EQ(naca_half_thickness("0012", true, 1.0), 0.0);  // closed exactly at x = 1
  EXPECT_LT(naca_half_thickness("0012", true, 1 - 1e-6), 1e-6);
  EXPECT_GT(naca_half_thickness("0012", true, 1 - 1e-6), 0.0);
  for (double x : {0.01, 0.3, 0.7, 0.99})  // the original equation rescaled by the chord c0
    EXPECT_NEAR(naca_half_thickness("0012", true, x), naca4_yt(0.12, c0 * x) / c0, 1e-15) << x;
}

TEST(NacaSection, CamberAndSurface) {
  const NacaSection s = parse_naca("2412", true);
  EXPECT_FALSE(s.symmetric());
  EXPECT_NEAR(s.camber(0.4), 0.02, 1e-15);  // maximum camber 2 % at 40 %
  EXPECT_NEAR(s.camber_slope(0.4), 0.0, 1e-15);
  EXPECT_EQ(s.camber(0.0), 0.0);
  EXPECT_NEAR(s.camber(1.0), 0.0, 1e-15);
  EXPECT_NEAR(naca_camber("2412", 0.2), 0.02 / 0.16 * (0.8 * 0.2 - 0.04), 1e-15);
  // Thickness laid off normal to the camber line: the surface point is y_t away from it.
  const double x = 0.3, th = std::atan(s.camber_slope(x));
  const Point2 up = s.surface(x, true), lo = s.surface(x, false);
  EXPECT_NEAR(std::hypot(up.x - x, up.y - s.camber(x)), s.half_thickness(x), 1e-15);
  EXPECT_NEAR((up.x - x) * std::cos(th) + (up.y - s.camber(x)) * std::sin(th), 0.0, 1e-15);
  EXPECT_NEAR(0.5 * (up.x + lo.x), x, 1e-15);
  EXPECT_EQ(s.surface(0.0, true).x, 0.0);
  EXPECT_EQ(s.surface(0.0, false).y, 0.0);
}

TEST(NacaSection, Naca65A004MatchesReferenceOrdinates) {
  const std::string path = std::string(STILLGRID_DATA_DIR) + "/naca65a004_ordinates.csv";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open " << path;
  std::string line;
  int rows = 0;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // x_pct,half_thickness_pct_ZONA,half_thickness_frac_AGARD765_SDPM
      header = false;
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    double x_pct, zona_pct, agard;
    ASSERT_TRUE(row >> x_pct >> zona_pct >> agard) << line;
    const double y = naca_half_thickness("65A004", true, x_pct / 100);
    EXPECT_NEAR(y, agard, 1e-4) << "x = " << x_pct << " %";
    EXPECT_NEAR(y, zona_pct / 100, 1e-4) << "x = " << x_pct << " %";
    ++rows;
  }
  EXPECT_EQ(rows, 26);
}

TEST(NacaSection, Naca65ASmoothAndScaled) {
  // One maximum (near 40-45 %), no wiggles from the spline; thickness scales with the name.
  double prev = 0, x_max = 0, y_max = 0;
  int sign_changes = 0, last_sign = 1;
  for (int k = 1; k <= 4000; ++k) {
    const double x = k / 4000.0, y = naca_half_thickness("65A004", true, x);
    const int sign = y >= prev ? 1 : -1;
    if (sign != last_sign) ++sign_changes;
    last_sign = sign;
    if (y > y_max) y_max = y, x_max = x;
    prev = y;
  }
  EXPECT_EQ(sign_changes, 1);
  EXPECT_NEAR(2 * y_max, 0.04, 2e-4);
  EXPECT_GT(x_max, 0.38);
  EXPECT_LT(x_max, 0.47);
  EXPECT_EQ(naca_half_thickness("65A004", true, 1.0), 0.0);  // closed trailing edge
  EXPECT_NEAR(naca_half_thickness("65A006", true, 0.3),
              1.5 * naca_half_thickness("65A004", true, 0.3), 1e-15);
  const NacaSection s = parse_naca("65A004", false);
  EXPECT_EQ(s.family, NacaFamily::Series65A);
  EXPECT_TRUE(s.sharp_te);
  EXPECT_GT(s.le_radius(), 5e-4);  // about 0.1 % chord
  EXPECT_LT(s.le_radius(), 1.5e-3);
}

TEST(NacaSection, BadNamesThrow) {
  for (const char* name : {"0x12", "", "012", "00120", "0000", "2012", "0412", "65A013", "65B004",
                           "65A000", "NACA0012"})
    EXPECT_THROW(parse_naca(name, true), InputError) << name;
  try {
    parse_naca("0x12", true);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("CGridSpec.airfoil '0x12'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("65A004"), std::string::npos);
  }
}

// ---- distributions -----------------------------------------------------------------------------

TEST(Distribution, GeometricEndsAndRatio) {
  const std::vector<double> s = geometric_distribution(32, 25.0, 1e-3);
  ASSERT_EQ(s.size(), 33u);
  EXPECT_EQ(s.front(), 0.0);
  EXPECT_EQ(s.back(), 25.0);
  EXPECT_NEAR(s[1], 1e-3, 1e-12);
  const double r = geometric_ratio(32, 25.0, 1e-3);
  for (int k = 1; k < 32; ++k) EXPECT_NEAR((s[k + 1] - s[k]) / (s[k] - s[k - 1]), r, 1e-9);
  EXPECT_NEAR(geometric_ratio(10, 1.0, 0.1), 1.0, 1e-12);  // uniform
  EXPECT_LT(geometric_ratio(10, 1.0, 0.2), 1.0);           // shrinking
}

TEST(Distribution, VinokurEndSpacings) {
  const std::array<std::array<double, 2>, 4> cases{
      {{0.002, 0.01}, {0.01, 0.002}, {0.0005, 0.004}, {0.01, 0.03}}};
  for (const auto& [d0, d1] : cases) {
    const std::vector<double> s = vinokur_distribution(64, d0, d1);
    EXPECT_EQ(s.front(), 0.0);
    EXPECT_EQ(s.back(), 1.0);
    for (int k = 0; k < 64; ++k) EXPECT_GT(s[k + 1], s[k]);
    // The prescribed end slopes ds/dξ are the first and last cells up to O(δ/n) (δ the
    // stretching parameter, 4.7 for the strongest case here).
    EXPECT_NEAR(s[1] / d0, 1.0, 0.1) << d0 << " " << d1;
    EXPECT_NEAR((1 - s[63]) / d1, 1.0, 0.1) << d0 << " " << d1;
  }
  const std::vector<double> u = vinokur_distribution(64, 1.0 / 64, 1.0 / 64);
  for (int k = 0; k <= 64; ++k) EXPECT_NEAR(u[k], k / 64.0, 1e-12);
}

// ---- the C grid --------------------------------------------------------------------------------

TEST(CGrid, LayoutPatchesAndConnections) {
  const CGridSpec s = spec_of("0012", true, 64, 16, 16);
  const Grid g = make_airfoil_cgrid(s);
  ASSERT_EQ(g.blocks.size(), 1u);
  const Block& b = g.blocks[0];
  const int ni = 2 * 16 + 64, nj = 16;
  EXPECT_EQ(b.cells, (Index3{ni, nj, 1}));
  ASSERT_EQ(b.nodes.size(), std::size_t(ni + 1) * (nj + 1) * 2);
  // Leading edge, trailing edge, exits.
  EXPECT_EQ(b.node(ni / 2, 0, 0).x, 0.0);
  EXPECT_EQ(b.node(ni / 2, 0, 0).y, 0.0);
  EXPECT_EQ(b.node(16, 0, 0).x, 1.0);
  EXPECT_EQ(b.node(16, 0, 0).y, 0.0);
  EXPECT_GE(b.node(0, 0, 0).x, 1 + s.farfield);
  EXPECT_EQ(b.node(0, 0, 0).x, b.node(ni, 0, 0).x);
  for (int j = 0; j <= nj; ++j)  // vertical exit lines, lower one below the cut
    for (int i : {0, ni}) {
      EXPECT_EQ(b.node(i, j, 0).x, b.node(0, 0, 0).x);
      if (j > 0) {
        EXPECT_EQ(b.node(i, j, 0).y < 0, i == 0);
      }
    }
  // Exact extrusion: z = 0 and span, x and y copied.
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) {
      EXPECT_EQ(b.node(i, j, 0).z, 0.0);
      EXPECT_EQ(b.node(i, j, 1).z, s.span);
      EXPECT_EQ(bits(b.node(i, j, 0).x), bits(b.node(i, j, 1).x));
      EXPECT_EQ(bits(b.node(i, j, 0).y), bits(b.node(i, j, 1).y));
    }

  auto count = [&](const std::string& name) {
    int n = 0;
    for (const auto& p : g.patches) n += p.name == name;
    return n;
  };
  EXPECT_EQ(g.patches.size(), 6u);
  EXPECT_EQ(count("airfoil"), 1);
  EXPECT_EQ(count("farfield"), 3);
  EXPECT_EQ(count("symmetry"), 2);
  for (const auto& p : g.patches) {
    EXPECT_EQ(p.block, 0);
    if (p.name == "airfoil") {
      EXPECT_EQ(p.type, BcType::Wall);
      EXPECT_EQ(p.range.begin, (Index3{16, 0, 0}));
      EXPECT_EQ(p.range.end, (Index3{16 + 64, 0, 1}));
      EXPECT_EQ(p.range.side(b), Side::JMin);
    } else if (p.name == "farfield") {
      EXPECT_EQ(p.type, BcType::Farfield);
      const Side side = p.range.side(b);
      EXPECT_TRUE(side == Side::JMax || side == Side::IMin || side == Side::IMax);
      EXPECT_EQ(p.range.begin, whole_face(b, side).begin);
      EXPECT_EQ(p.range.end, whole_face(b, side).end);
    } else {
      EXPECT_EQ(p.type, BcType::Symmetry);
      const Side side = p.range.side(b);
      EXPECT_TRUE(side == Side::KMin || side == Side::KMax);
    }
  }
  ASSERT_EQ(g.connections.size(), 2u);
  const Connection& lo = g.connections[0];
  const Connection& up = g.connections[1];
  for (const Connection* c : {&lo, &up}) {
    EXPECT_EQ(c->block_a, 0);
    EXPECT_EQ(c->block_b, 0);
    EXPECT_EQ(c->transform, (std::array<int, 3>{-1, -2, 3}));
  }
  EXPECT_EQ(lo.range_a.begin, (Index3{0, 0, 0}));
  EXPECT_EQ(lo.range_a.end, (Index3{16, 0, 1}));
  EXPECT_EQ(lo.range_b.begin, (Index3{ni, 0, 0}));
  EXPECT_EQ(lo.range_b.end, (Index3{16 + 64, 0, 1}));
  EXPECT_EQ(up.range_a.begin, (Index3{16 + 64, 0, 0}));
  EXPECT_EQ(up.range_a.end, (Index3{ni, 0, 1}));
  EXPECT_EQ(up.range_b.begin, (Index3{16, 0, 0}));
  EXPECT_EQ(up.range_b.end, (Index3{0, 0, 1}));
  // The mesh layer's own checker agrees (every face covered once, connections match).
  EXPECT_NO_THROW(validate_topology(g, "gridgen test"));
}

TEST(CGrid, PositiveVolumes) {
  struct Case {
    const char* airfoil;
    bool sharp;
    int n_airfoil, n_wake, n_normal, iterations;
  };
  for (const Case& c :
       {Case{"0012", true, 64, 16, 16, 300}, Case{"0012", true, 512, 64, 128, 300},
        Case{"0012", true, 128, 32, 32, 0}, Case{"0012", true, 1024, 16, 16, 300},
        Case{"0012", true, 64, 64, 256, 300}, Case{"0012", false, 128, 32, 32, 300},
        Case{"0012", false, 64, 16, 16, 300}, Case{"2412", true, 128, 24, 48, 300},
        Case{"2412", false, 256, 32, 64, 300}, Case{"65A004", true, 128, 32, 32, 300},
        Case{"9410", true, 96, 16, 24, 300}}) {
    CGridSpec s = spec_of(c.airfoil, c.sharp, c.n_airfoil, c.n_wake, c.n_normal);
    s.smoothing_iterations = c.iterations;
    s.span = 0.25;
    const Grid g = make_airfoil_cgrid(s);
    const std::vector<double> v = cell_volumes(g.blocks[0]);
    ASSERT_EQ(long(v.size()), g.cell_count());
    int bad = 0;
    for (double x : v) bad += !(x > 0);
    EXPECT_EQ(bad, 0) << c.airfoil << (c.sharp ? " sharp " : " blunt ") << c.n_airfoil << "x"
                      << c.n_wake << "x" << c.n_normal;
  }
}

TEST(CGrid, MirrorSymmetricBitForBit) {
  for (bool sharp : {true, false}) {
    const Grid g = make_airfoil_cgrid(spec_of("0012", sharp, 128, 32, 32));
    const Block& b = g.blocks[0];
    const int ni = b.cells.i;
    int bad = 0;
    for (int k = 0; k <= 1; ++k)
      for (int j = 0; j <= b.cells.j; ++j)
        for (int i = 0; i <= ni; ++i) {
          const Vec3 p = b.node(i, j, k), q = b.node(ni - i, j, k);
          bad += bits(p.x) != bits(q.x) || p.y != -q.y || bits(p.z) != bits(q.z);
        }
    EXPECT_EQ(bad, 0) << (sharp ? "sharp" : "blunt");
  }
  // 65A sections are symmetric as well.
  const Grid g = make_airfoil_cgrid(spec_of("65A004", true, 64, 16, 16));
  const Block& b = g.blocks[0];
  for (int j = 0; j <= b.cells.j; ++j)
    for (int i = 0; i <= b.cells.i; ++i) {
      ASSERT_EQ(bits(b.node(i, j, 0).x), bits(b.node(b.cells.i - i, j, 0).x));
      ASSERT_EQ(b.node(i, j, 0).y, -b.node(b.cells.i - i, j, 0).y);
    }
}

TEST(CGrid, WakeCutNodesCoincideBitForBit) {
  for (const char* airfoil : {"0012", "2412"})
    for (bool sharp : {true, false}) {
      const Grid g = make_airfoil_cgrid(spec_of(airfoil, sharp, 96, 24, 24));
      const Block& b = g.blocks[0];
      const int ni = b.cells.i, n_wake = 24;
      for (int k = 0; k <= 1; ++k)
        for (int i = 0; i <= n_wake; ++i) {
          const Vec3 lo = b.node(i, 0, k), up = b.node(ni - i, 0, k);
          EXPECT_EQ(bits(lo.x), bits(up.x)) << airfoil << " i=" << i;
          EXPECT_EQ(bits(lo.y), bits(up.y)) << airfoil << " i=" << i;
          EXPECT_EQ(lo.y, 0.0);
        }
      // The cut runs downstream from the trailing edge / base mid point (1, 0).
      EXPECT_EQ(b.node(n_wake, 0, 0).x, 1.0);
      for (int i = 0; i < n_wake; ++i) EXPECT_GT(b.node(i, 0, 0).x, b.node(i + 1, 0, 0).x);
    }
}

TEST(CGrid, FarFieldDistance) {
  for (double farfield : {20.0, 25.0, 50.0}) {
    CGridSpec s = spec_of("2412", false, 64, 16, 16);
    s.farfield = farfield;
    const Grid g = make_airfoil_cgrid(s);
    const Block& b = g.blocks[0];
    const std::vector<Vec3> wall = section_polyline(s, 2000);
    double d_min = 1e300;
    for (int i = 0; i <= b.cells.i; ++i)
      d_min = std::min(d_min, distance_to_polyline(b.node(i, b.cells.j, 0), wall));
    for (int j = 0; j <= b.cells.j; ++j)
      for (int i : {0, b.cells.i})
        d_min = std::min(d_min, distance_to_polyline(b.node(i, j, 0), wall));
    EXPECT_GE(d_min, farfield) << farfield;
    EXPECT_LT(d_min, farfield + 1.0) << farfield;
  }
}

TEST(CGrid, WallNodesLieOnTheSection) {
  // Symmetric sections: |y| equals the half-thickness at the node's x (to round-off).
  for (const char* airfoil : {"0012", "65A004"})
    for (bool sharp : {true, false}) {
      const CGridSpec s = spec_of(airfoil, sharp, 128, 16, 16);
      const Grid g = make_airfoil_cgrid(s);
      const Block& b = g.blocks[0];
      const int base = blunt_base_cells(s) / 2;
      for (int i = 16 + base; i <= 16 + 128 - base; ++i) {
        const Vec3 p = b.node(i, 0, 0);
        EXPECT_NEAR(std::abs(p.y), naca_half_thickness(airfoil, sharp, p.x), 1e-15)
            << airfoil << " i=" << i;
        if (i > 16 && i < 16 + 128) {
          EXPECT_EQ(p.y < 0, i < 16 + 64) << i;
        }
      }
      for (int q = 0; q <= base; ++q) {  // a blunt base lies on x = 1
        EXPECT_EQ(b.node(16 + q, 0, 0).x, 1.0);
        EXPECT_EQ(b.node(16 + 128 - q, 0, 0).x, 1.0);
      }
    }
  // Cambered section: every wall node within 1e-7 of the densely sampled section.
  for (bool sharp : {true, false}) {
    const CGridSpec s = spec_of("2412", sharp, 128, 16, 16);
    const Grid g = make_airfoil_cgrid(s);
    const std::vector<Vec3> wall = section_polyline(s);
    for (int i = 16; i <= 16 + 128; ++i)
      EXPECT_LT(distance_to_polyline(g.blocks[0].node(i, 0, 0), wall), 1e-7) << i;
  }
}

TEST(CGrid, FirstCellHeightAndOrthogonality) {
  for (double h : {1e-3, 2e-5}) {
    CGridSpec s = spec_of("0012", true, 256, 32, 64);
    s.wall_spacing = h;
    const Grid g = make_airfoil_cgrid(s);
    const Block& b = g.blocks[0];
    for (int i = 32; i <= 32 + 256; ++i) {
      const double d = norm(b.node(i, 1, 0) - b.node(i, 0, 0));
      EXPECT_NEAR(d / h, 1.0, 1e-3) << "i=" << i;
    }
    const CGridQuality q = measure_cgrid(g, s);
    EXPECT_GT(q.min_wall_angle_deg, 89.0);
    EXPECT_GT(q.min_cut_angle_deg, 89.9);
    EXPECT_LT(q.max_wall_spacing_error, 1e-3);
    EXPECT_GT(q.min_area, 0.0);
  }
  // Automatic spacing: 4/n_normal².
  const CGridSpec s = spec_of("2412", true, 128, 32, 32);
  const Grid g = make_airfoil_cgrid(s);
  EXPECT_NEAR(norm(g.blocks[0].node(96, 1, 0) - g.blocks[0].node(96, 0, 0)), 4.0 / 1024, 1e-5);
}

TEST(CGrid, Quality) {
  const CGridSpec s;  // the defaults: NACA 0012 (sharp), 128 + 2×32 by 32 cells
  const CGridQuality q = measure_cgrid(make_airfoil_cgrid(s), s);
  EXPECT_GT(q.min_angle_deg, 45.0);
  EXPECT_LT(q.max_area_ratio, 2.0);
  EXPECT_GT(q.min_wall_angle_deg, 89.0);
  // The algebraic grid alone is valid but less orthogonal at the nose.
  CGridSpec a = s;
  a.smoothing_iterations = 0;
  const CGridQuality qa = measure_cgrid(make_airfoil_cgrid(a), a);
  EXPECT_GT(qa.min_area, 0.0);
  EXPECT_LT(qa.min_wall_angle_deg, q.min_wall_angle_deg);
}

TEST(CGrid, BadSpecsThrowInputError) {
  auto expect_bad = [](CGridSpec s, const std::string& field) {
    try {
      make_airfoil_cgrid(s);
      ADD_FAILURE() << "accepted " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("CGridSpec." + field), std::string::npos) << e.what();
    }
  };
  CGridSpec s;
  s.airfoil = "0x12";
  expect_bad(s, "airfoil");
  s = {};
  s.n_airfoil = 127;
  expect_bad(s, "n_airfoil");
  s.n_airfoil = 14;
  expect_bad(s, "n_airfoil");
  s = {};
  s.sharp_te = false;
  s.n_airfoil = 18;  // 4 of them on the base
  expect_bad(s, "n_airfoil");
  s = {};
  s.n_wake = 1;
  expect_bad(s, "n_wake");
  s = {};
  s.wake_aspect = 0.5;
  expect_bad(s, "wake_aspect");
  s = {};
  s.n_normal = 3;
  expect_bad(s, "n_normal");
  s = {};
  s.farfield = 19.9;
  expect_bad(s, "farfield");
  s.farfield = std::nan("");
  expect_bad(s, "farfield");
  s = {};
  s.wall_spacing = -1e-3;
  expect_bad(s, "wall_spacing");
  s.wall_spacing = 1.0;  // 32 cells cannot stretch outwards from a 1-chord first cell
  expect_bad(s, "wall_spacing");
  s = {};
  s.span = 0;
  expect_bad(s, "span");
  s = {};
  s.smoothing_iterations = -1;
  expect_bad(s, "smoothing_iterations");
  EXPECT_NO_THROW(validate(CGridSpec{}));
}

}  // namespace
