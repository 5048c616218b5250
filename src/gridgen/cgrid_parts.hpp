// Internal pieces of the airfoil C-grid generator (airfoil.cpp): index layout, boundary
// distributions, the square-root plane and the algebraic line family. Not part of the public API.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "gridgen/airfoil.hpp"
#include "gridgen/elliptic.hpp"

namespace sg::gridgen::detail {

constexpr double kPi = std::numbers::pi;
constexpr int kBaseCellsPerSide = 2;      // blunt trailing edge: 4 base cells in all
constexpr double kFarfieldCentreX = 0.5;  // centre of the far-field semicircle

inline double dist(Point2 a, Point2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
inline Point2 lerp(Point2 a, Point2 b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}
// Mirror image in y = 0; zeros stay +0 so that mirrored nodes on the axis are bit-identical.
inline Point2 mirror(Point2 p) {
  return {p.x, p.y == 0 ? 0.0 : -p.y};
}
// Shoelace area of the quadrilateral a b c d (counter-clockwise positive).
inline double quad_area(Point2 a, Point2 b, Point2 c, Point2 d) {
  return 0.5 * ((a.x * b.y - b.x * a.y) + (b.x * c.y - c.x * b.y) + (c.x * d.y - d.x * c.y) +
                (d.x * a.y - a.x * d.y));
}

// Node indices of the C: i = 0 lower exit … te_lower (trailing edge or base mid point M) … the
// lower base … lower surface … i_le nose … upper surface … upper base … te_upper … ni upper exit.
struct Layout {
  int n_wake = 0, n_airfoil = 0, nj = 0;
  int base_half = 0;  // base cells per side (blunt trailing edge), 0 if sharp
  int n_surf = 0;     // surface cells per side
  int ni = 0, i_le = 0;

  int te_lower() const { return n_wake; }
  int te_upper() const { return n_wake + n_airfoil; }
  bool on_cut(int i) const { return i < te_lower() || i > te_upper(); }
  bool on_base(int i) const { return base_half > 0 && base_distance(i) == 0; }
  // Index distance to the nearest base node (0 on the base, M and the corners included).
  int base_distance(int i) const {
    const int lo = std::max({te_lower() - i, i - (te_lower() + base_half), 0});
    const int up = std::max({(te_upper() - base_half) - i, i - te_upper(), 0});
    return std::min(lo, up);
  }
  // −1 lower side, +1 upper side, 0 the nose row.
  int side(int i) const { return i < i_le ? -1 : (i > i_le ? 1 : 0); }
};

Layout make_layout(const CGridSpec& spec);

// Boundary node distributions in the physical plane.
struct Boundaries {
  std::vector<Point2> inner;           // j = 0, i = 0..ni (wake cut, wall)
  std::vector<Point2> outer;           // j = nj, i = 0..ni (the C)
  std::vector<Point2> exit;            // i = 0 exit line, j = 0..nj (i = ni: its mirror image)
  std::vector<double> wake_x;          // wake nodes from the trailing edge (k = 0) to the exit
  std::vector<double> height;          // first-cell height target at every j = 0 node
  std::vector<double> nominal_height;  // the same without the reduction next to a blunt base
  double ds_te = 0, x_exit = 0, radius = 0;
  double wall_spacing = 0;      // the wall height target away from a blunt base
  double base_half_height = 0;  // y_t(1) of a blunt section, 0 if sharp
  double x_b = 0;               // branch point of the square-root plane
};

Boundaries make_boundaries(const CGridSpec& spec, const NacaSection& sec, const Layout& l);

// w = √(z − z_b), z_b = (x_b, 0) inside the nose, on the sheet of one side of the chord line and
// wake cut (lower: Re w < 0, upper: Re w > 0). Conformal: angles are kept.
struct SqrtMap {
  double x_b = 0;

  // Points on the cut and on the axis ahead of z_b are mapped exactly (no sin π round-off).
  cplx to_w(Point2 z, int side) const {
    const double dx = z.x - x_b;
    if (z.y == 0 && dx > 0) return {(side < 0 ? -1.0 : 1.0) * std::sqrt(dx), 0.0};
    if (z.y == 0) return {0.0, std::sqrt(-dx)};
    double theta = std::atan2(z.y, dx);
    if (side > 0 && theta < -0.5 * kPi) theta += 2 * kPi;
    if (side < 0 && theta < 0.5 * kPi) theta += 2 * kPi;
    return std::polar(std::sqrt(std::hypot(dx, z.y)), 0.5 * theta);
  }
  Point2 to_z(cplx w) const {
    return {w.real() * w.real() - w.imag() * w.imag() + x_b, 2 * w.real() * w.imag()};
  }
};

// The algebraic grid in the w plane (see cgrid_algebraic.cpp).
NodeArray2 algebraic_grid(const Layout& l, const Boundaries& b, const SqrtMap& map);

}  // namespace sg::gridgen::detail
