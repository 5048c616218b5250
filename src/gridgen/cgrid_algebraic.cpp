// Algebraic C grid in the square-root plane w = √(z − z_b): one grid line per bottom node from a
// family that cannot cross, nodes placed along it by physical arc length.
#include <algorithm>

#include "gridgen/cgrid_parts.hpp"
#include "gridgen/distribution.hpp"

namespace sg::gridgen::detail {

namespace {

// One grid line of the family u² − κ v² = ξ_v² − κ η0² (w = u + iv), from its foot (ξ_v, η0) on
// the bottom to the far field at height η1, parametrised by s ∈ [0, 1] with v linear in s.
// In z = w² + z_b: x = ξ_v² − κη0² + x_b + (κ − 1) v², y = 2uv, so the line leaves the cut
// normally and bends as (κ − 1) v²: κ = 1 is the vertical line x = const (the wake lines near
// the exit), κ < 1 leans forward (κ = 0 is the parabola Re w = const through the nose), κ > 1
// backward. For two lines a, b with |ξ_a| < |ξ_b| the difference u_b² − u_a² is linear in v²,
// so lines whose feet and far-field ends are both in order never cross.
// A blunt-base line starts at its true node p0 and joins the family curve of its virtual foot
// ξ_v within s ≈ ℓ_k: u += (Re p0 − ξ_v)(1 − k(s)), k(s) = (1 − e^{−s/ℓ_k})/(1 − e^{−1/ℓ_k}).
struct LineShape {
  cplx p0;
  double xi_v = 0, kappa = 1, eta1 = 1, sign = 1, l_k = 0;

  cplx operator()(double s) const {
    const double eta0 = p0.imag();
    const double v = eta0 + (eta1 - eta0) * s;
    double u = sign * std::sqrt(std::max(xi_v * xi_v + kappa * (v * v - eta0 * eta0), 0.0));
    if (l_k > 0) u += (p0.real() - xi_v) * (1 - std::expm1(-s / l_k) / std::expm1(-1 / l_k));
    return {u, v};
  }
};

// Blunt base: in w the base is a short vertical step of height h (M at the bottom, the corner C
// at the top) between the wake and the surface. Its lines get virtual feet shifted sideways (into
// the wake) by a = h'(¼ + ½f), f = 0 at C … 1 at M, h' = min(h, gap to the first wake node), over
// a turn length ℓ_k: C and M leave at about 45° (the bisectors of their corners), the nodes
// between nearly normal to the base (ℓ_k three times shorter). The shifts grow towards M, so the
// lines stay in order.
void base_feet(const Layout& l, const std::vector<cplx>& bottom, double radius,
               std::vector<double>& foot, std::vector<double>& l_k) {
  const int m = l.base_half;
  const double height = std::sqrt(radius);  // ≈ Im w of the far field
  for (int side : {-1, 1}) {
    const int te = side < 0 ? l.te_lower() : l.te_upper();
    const int corner = te - side * m;
    const double step = std::abs(bottom[corner] - bottom[te]);
    const double gap = std::abs(bottom[te + side].real() - bottom[te].real());
    const double h = std::min(step, gap);
    for (int q = 0; q <= m; ++q) {
      const int i = corner + side * q;
      const double a = h * (0.25 + 0.5 * double(q) / m);
      foot[i] = bottom[i].real() + side * a;
      l_k[i] = a / (height * (q == 0 || q == m ? 1.0 : 3.0));
    }
  }
}

// The line of every interior column: foot from the bottom node (virtual on a blunt base), κ from
// the two ends, u1² − κ v1² = ξ_v² − κ η0², so that it ends on its far-field node.
std::vector<LineShape> line_family(const Layout& l, const Boundaries& b, const SqrtMap& map) {
  std::vector<cplx> bottom(l.ni + 1), top(l.ni + 1);
  for (int i = 0; i <= l.ni; ++i) {
    const int side = l.side(i) == 0 ? 1 : l.side(i);
    bottom[i] = map.to_w(b.inner[i], side);
    top[i] = map.to_w(b.outer[i], side);
  }
  std::vector<double> foot(l.ni + 1), l_k(l.ni + 1, 0.0);
  for (int i = 0; i <= l.ni; ++i) foot[i] = bottom[i].real();
  if (l.base_half > 0) base_feet(l, bottom, b.radius, foot, l_k);

  std::vector<LineShape> lines(l.ni + 1);
  for (int i = 1; i < l.ni; ++i) {
    LineShape& line = lines[i];
    const double eta0 = bottom[i].imag();
    line.p0 = bottom[i];
    line.xi_v = foot[i];
    const double u1 = top[i].real(), v1 = top[i].imag();
    line.kappa = (u1 * u1 - foot[i] * foot[i]) / (v1 * v1 - eta0 * eta0);
    line.eta1 = top[i].imag();
    line.sign = l.side(i) < 0 ? -1.0 : 1.0;
    line.l_k = l_k[i];
  }
  return lines;
}

// A line sampled densely (geometrically in s from 1e−9, to resolve the first cell), with its
// cumulative physical arc length and the level along which its nodes are placed.
struct SampledLine {
  std::vector<double> s, arc, level;
};

SampledLine sample_line(const LineShape& line, const SqrtMap& map) {
  constexpr int samples = 1500;
  constexpr double s_min = 1e-9;
  static const std::vector<double> s = [] {
    std::vector<double> v(samples + 1, 0.0);
    const double q = std::pow(1.0 / s_min, 1.0 / (samples - 1));
    for (int k = 1; k <= samples; ++k) v[k] = s_min * std::pow(q, k - 1);
    v[samples] = 1.0;
    return v;
  }();
  SampledLine sl{s, std::vector<double>(samples + 1, 0.0), {}};
  Point2 prev = map.to_z(line(0.0));
  for (int k = 1; k <= samples; ++k) {
    const Point2 z = map.to_z(line(s[k]));
    sl.arc[k] = sl.arc[k - 1] + dist(z, prev);
    prev = z;
  }
  sl.level = sl.arc;
  return sl;
}

double segment_distance(Point2 p, Point2 a, Point2 b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double t =
      std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  return std::hypot(p.x - a.x - t * ux, p.y - a.y - t * uy);
}

// Near a blunt base the lines leave the base, its corners and the cut in different directions,
// and equal arc lengths would put the nodes of neighbouring lines at very different distances
// from the wall. There the nodes are placed on the level λ = d + b(d)(s − d) instead of the arc
// length s, d the distance from the nearby wall and cut (running maximum along the line),
// b = smoothstep((d − 2h)/38h), h the base half height: the first layers follow the offset curves
// of the base (they wrap around it like an O grid), the outer ones the arc length. λ is monotone
// along the line (d' ≥ 0 and s ≥ d).
void base_levels(SampledLine& sl, const LineShape& line, const std::vector<Point2>& wall, double h,
                 const SqrtMap& map) {
  double d_max = 0;
  for (std::size_t k = 0; k < sl.s.size(); ++k) {
    const Point2 z = map.to_z(line(sl.s[k]));
    double d = 1e300;
    for (std::size_t q = 0; q + 1 < wall.size(); ++q)
      d = std::min(d, segment_distance(z, wall[q], wall[q + 1]));
    d_max = std::max(d_max, std::min(d, sl.arc[k]));
    const double x = std::clamp((d_max - 2 * h) / (38 * h), 0.0, 1.0);
    sl.level[k] = d_max + x * x * (3 - 2 * x) * (sl.arc[k] - d_max);
  }
}

// Levels of the nodes of a line of length `length`: geometric from the nominal first cell over the
// common reference length of all lines, so that equal j lie at equal distance from the wall and
// the j lines run smoothly from line to line. A smaller first cell (next to a blunt base) is
// blended in over the first layers, t = w t_small + (1 − w) t_nominal, w = e^{−(j−1)/3}
// (monotone since t_small ≤ t_nominal). Longer lines take up their excess in the outer nodes,
// t ← t + (length − ref)(t/ref)³ (monotone since length ≥ ref).
std::vector<double> node_levels(int nj, double length, double ref, double nominal, double first) {
  std::vector<double> t = geometric_distribution(nj, ref, nominal);
  if (first < nominal) {
    const std::vector<double> small = geometric_distribution(nj, ref, first);
    for (int j = 1; j < nj; ++j) {
      const double w = std::exp(-(j - 1) / 3.0);
      t[j] = w * small[j] + (1 - w) * t[j];
    }
  }
  for (double& x : t) x += (length - ref) * std::pow(x / ref, 3);
  t[nj] = length;
  return t;
}

// Nodes j = 1..nj−1 of column i at the levels `target`: s interpolated between the samples and
// the line evaluated there, so the nodes lie exactly on the line.
void place_line(NodeArray2& w, int i, const LineShape& line, const SampledLine& sl,
                const std::vector<double>& target, cplx top) {
  const int samples = int(sl.s.size()) - 1;
  int k = 0;
  for (int j = 1; j < w.nj; ++j) {
    while (k < samples - 1 && sl.level[k + 1] < target[j]) ++k;
    const double f = (target[j] - sl.level[k]) / (sl.level[k + 1] - sl.level[k]);
    w(i, j) = line(sl.s[k] + f * (sl.s[k + 1] - sl.s[k]));
  }
  w(i, 0) = line.p0;
  w(i, w.nj) = top;
}

}  // namespace

NodeArray2 algebraic_grid(const Layout& l, const Boundaries& b, const SqrtMap& map) {
  NodeArray2 w(l.ni, l.nj);
  for (int j = 0; j <= l.nj; ++j) {
    w(0, j) = map.to_w(b.exit[j], -1);
    w(l.ni, j) = map.to_w(mirror(b.exit[j]), 1);
  }
  const std::vector<LineShape> lines = line_family(l, b, map);
  double ref = b.radius;  // the exit lines are R long
  for (int i = 1; i < l.ni; ++i) ref = std::min(ref, sample_line(lines[i], map).arc.back());

  // Blunt base: the wall and cut within `window` nodes of each half of the base (fewer where the
  // cut is shorter than that).
  constexpr int window = 16;
  auto inner_nodes = [&](int lo, int hi) {
    return std::vector<Point2>(b.inner.begin() + std::max(lo, 0),
                               b.inner.begin() + std::min(hi, l.ni) + 1);
  };
  std::vector<Point2> near_lo, near_up;
  if (l.base_half > 0) {
    near_lo = inner_nodes(l.te_lower() - window - 4, l.te_lower() + l.base_half + window + 4);
    near_up = inner_nodes(l.te_upper() - l.base_half - window - 4, l.te_upper() + window + 4);
  }
  for (int i = 1; i < l.ni; ++i) {
    SampledLine sl = sample_line(lines[i], map);
    if (l.base_half > 0 && l.base_distance(i) <= window)
      base_levels(sl, lines[i], i < l.i_le ? near_lo : near_up, b.base_half_height, map);
    const std::vector<double> target =
        node_levels(l.nj, sl.arc.back(), ref, b.nominal_height[i], b.height[i]);
    const int side = l.side(i) == 0 ? 1 : l.side(i);
    place_line(w, i, lines[i], sl, target, map.to_w(b.outer[i], side));
  }
  return w;
}

}  // namespace sg::gridgen::detail
