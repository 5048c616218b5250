// Wing C-H grid generator: validation, layout, the spanwise distribution, the per-plane thinning
// and planform maps of one 2D section grid, and the block/patch/connection assembly (wing.hpp).
#include "gridgen/wing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "gridgen/airfoil.hpp"
#include "gridgen/distribution.hpp"
#include "gridgen/naca.hpp"
#include "mesh/metrics.hpp"

namespace sg::gridgen {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNearField = 0.25;      // root chords from the chord line kept exactly similar
constexpr double kBlendWidths = 3.0;     // Gaussian widths from the near field to the far field
constexpr double kThinning = 1.0;        // root chords over which the thinning shift decays
constexpr double kSpanRelaxFrom = 0.25;  // of the far-field distance: where span_relax begins

double sweep_tip_le_x(const WingSpec& s) {
  // Quarter-chord line: x_qc(z) = ¼ c_root + z tan Λ, so x_le(tip) = ¼ (c_root − c_tip) + b tan Λ.
  return 0.25 * (s.root_chord - s.tip_chord) +
         s.semispan * std::tan(s.sweep_quarter_chord_deg * kPi / 180);
}

// Cells of a segment at refinement factor f, a multiple of 4 (the count itself at f = 1).
int refined(int n, double f) {
  if (f == 1.0) return n;
  return 4 * std::max(1, int(std::lround(f * n / 4)));
}

// The grid family of the convergence study: ×1, ×1.5, ×2, ×3, ×4 cells per direction (the
// default AGARD case: 30 720, 103 680, 245 760, 829 440 and 1 966 080 cells).
double refinement_factor(int r) {
  constexpr double f[] = {1.0, 1.5, 2.0, 3.0, 4.0};
  return f[r];
}

// Blend weight b(d) of the planform map, d the distance from the unit chord segment: 1 in the
// near field, then (e^{−u²} − e^{−U²})/(1 − e^{−U²}), u = (d − d0)/L, exactly 0 from the far field.
double planform_blend(double d, double farfield) {
  if (d <= kNearField) return 1.0;
  if (d >= farfield) return 0.0;
  const double width = (farfield - kNearField) / kBlendWidths;
  const double u = (d - kNearField) / width, floor = std::exp(-kBlendWidths * kBlendWidths);
  return std::max(0.0, (std::exp(-u * u) - floor) / (1 - floor));
}

// Weight of the wing's spanwise nodes at a node at distance d (root chords) from the chord
// segment (span_relax): 1 up to kSpanRelaxFrom of the far-field distance, then a cosine to 0 at
// the far field, so that it changes little from cell to cell even where they are long (the
// wake's last cells span chords).
double span_blend(double d, double farfield) {
  const double d0 = kSpanRelaxFrom * farfield;
  if (d <= d0) return 1.0;
  if (d >= farfield) return 0.0;
  return 0.5 * (1 + std::cos(kPi * (d - d0) / (farfield - d0)));
}

double chord_segment_distance(double x, double y) {
  const double dx = x < 0 ? x : (x > 1 ? x - 1 : 0.0);
  return std::hypot(dx, y);
}

// Thickness scale at every k node: 1 on the wing, ½(1 + cos πt) over the closure, 0 beyond.
std::vector<double> thickness_scale(const WingLayout& l, const std::vector<double>& z) {
  std::vector<double> s(l.nk + 1, 0.0);
  for (int k = 0; k <= l.k_tip; ++k) s[k] = 1.0;
  const double z0 = z[l.k_tip], z1 = z[l.k_close];
  for (int k = l.k_tip + 1; k < l.k_close; ++k)
    s[k] = 0.5 * (1 + std::cos(kPi * (z[k] - z0) / (z1 - z0)));
  return s;
}

// Spanwise node positions (m). The closure takes the last n_tip_closure cells of the semispan, of
// the tip spacing h each, so the closed tip lies at the semispan and the wetted planform is the
// wing's. Inboard of it Vinokur's two-sided stretching from the uniform spacing at the root to h
// (its tip input corrected until the last cell is h to round-off); outboard geometric from h, the
// ratio r chosen so that the outboard far field is span_farfield root chords beyond the closed
// tip: h r (r^{n_o} − 1)/(r − 1) = span_farfield · c_root.
std::vector<double> span_nodes(const WingSpec& spec, const WingLayout& l) {
  std::vector<double> z(l.nk + 1);
  const int n = l.n_span;
  const double h = l.tip_spacing, z_tip = spec.semispan - l.n_tip_closure * h;
  const double target = h / z_tip;
  double ds1 = target;
  std::vector<double> wing;
  for (int it = 0; it < 100; ++it) {
    wing = vinokur_distribution(n, 1.0 / n, ds1);
    const double last = wing[n] - wing[n - 1];
    if (std::abs(last / target - 1) < 1e-13) break;
    ds1 *= target / last;
  }
  for (int k = 0; k <= n; ++k) z[k] = z_tip * wing[k];
  z[l.k_tip] = z_tip;
  for (int k = l.k_tip + 1; k < l.k_close; ++k) z[k] = z_tip + (k - l.k_tip) * h;
  z[l.k_close] = spec.semispan;
  const double reach = spec.span_farfield * spec.root_chord;
  auto beyond_closure = [&](double r) {
    double len = 0, c = h * r;
    for (int q = 0; q < l.n_outboard; ++q, c *= r) len += c;
    return len;
  };
  double lo = 1.0, hi = 2.0;
  while (beyond_closure(hi) < reach) hi *= 2;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (beyond_closure(mid) < reach ? lo : hi) = mid;
  }
  const double r = hi;  // the far field at least `reach` beyond the closed tip
  double c = h * r;
  for (int k = l.k_close; k < l.nk; ++k, c *= r) z[k + 1] = z[k] + c;
  return z;
}

double dist(Point2 a, Point2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

Point2 at(const Block& b, int i, int j) {
  const Vec3& v = b.node(i, j, 0);
  return {v.x, v.y};
}

void add_topology(Grid& g, const WingLayout& l) {
  const Block& b = g.blocks[0];
  g.patches.push_back({0, {{l.te_lower, 0, 0}, {l.te_upper, 0, l.k_close}}, BcType::Wall, "wing"});
  g.patches.push_back({0, whole_face(b, Side::JMax), BcType::Farfield, "farfield"});
  g.patches.push_back({0, whole_face(b, Side::IMin), BcType::Farfield, "farfield"});
  g.patches.push_back({0, whole_face(b, Side::IMax), BcType::Farfield, "farfield"});
  g.patches.push_back({0, whole_face(b, Side::KMax), BcType::Farfield, "farfield"});
  g.patches.push_back({0, whole_face(b, Side::KMin), BcType::Symmetry, "symmetry"});
  // Self-connections on jmin, node (i, 0, k) ↔ (ni − i, 0, k): transform −1 (i reversed), −2
  // (out of one side is into the other), 3; range_a ascending, range_b its image (CGNS).
  auto cut = [&](int i0, int i1, int k0, const char* name) {
    Connection c;
    c.range_a = {{i0, 0, k0}, {i1, 0, l.nk}};
    c.range_b = {{l.ni - i0, 0, k0}, {l.ni - i1, 0, l.nk}};
    c.transform = {-1, -2, 3};
    c.name = name;
    g.connections.push_back(c);
    g.connections.push_back(reverse_connection(c));
  };
  cut(0, l.te_lower, 0, "wake_cut");
  cut(l.te_lower, l.i_le, l.k_close, "tip_sheet");
}

// Throws InputError naming the planform fields if a cell
// is folded (a planform too extreme for the far-field blend).
void check_volumes(const Block& b, const WingSpec& spec) {
  for (int k = 0; k < b.cells.k; ++k)
    for (int j = 0; j < b.cells.j; ++j)
      for (int i = 0; i < b.cells.i; ++i) {
        Vec3 x[8];
        for (int c = 0; c < 8; ++c) x[c] = b.node(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
        if (!(hex_volume(x) > 0))
          input_error(
              "WingSpec: cell ({}, {}, {}) of the wing grid is folded (root_chord = {}, "
              "tip_chord = {}, semispan = {}, tip leading edge x = {}); expected a planform "
              "with a smaller sweep or taper, or a larger WingSpec.farfield",
              i, j, k, spec.root_chord, spec.tip_chord, spec.semispan,
              spec.tip_le_x.value_or(sweep_tip_le_x(spec)));
      }
}

}  // namespace

void validate(const WingSpec& s) {
  NacaSection sec;
  try {
    sec = parse_naca(s.section, true);
  } catch (const InputError& e) {
    input_error("WingSpec.section = '{}': {}", s.section, e.what());
  }
  if (!sec.symmetric())
    input_error(
        "WingSpec.section = '{}': expected a symmetric section (65A0xx or 00xx): the tip closes "
        "onto the chord plane",
        s.section);
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(s.root_chord))
    input_error("WingSpec.root_chord = {}: expected a positive chord in m", s.root_chord);
  if (!positive(s.tip_chord) || !(s.tip_chord <= s.root_chord))
    input_error("WingSpec.tip_chord = {}: expected a positive chord in m, at most root_chord = {}",
                s.tip_chord, s.root_chord);
  if (!positive(s.semispan))
    input_error("WingSpec.semispan = {}: expected a positive semispan in m", s.semispan);
  if (!(std::abs(s.sweep_quarter_chord_deg) < 70))
    input_error("WingSpec.sweep_quarter_chord_deg = {}: expected a sweep in (-70, 70) degrees",
                s.sweep_quarter_chord_deg);
  if (s.tip_le_x && !(std::abs(*s.tip_le_x) <= 3 * s.semispan))
    input_error("WingSpec.tip_le_x = {}: expected a leading-edge x of the tip within 3 semispans",
                *s.tip_le_x);
  if (s.refinement < 0 || s.refinement > 4)
    input_error(
        "WingSpec.refinement = {}: expected 0 (default), 1 (x1.5), 2 (x2), 3 (x3) or 4 (x4)",
        s.refinement);
  if (s.n_chord < 16 || s.n_chord % 2 != 0)
    input_error("WingSpec.n_chord = {}: expected an even number of wall cells >= 16", s.n_chord);
  if (s.n_wake < 2)
    input_error("WingSpec.n_wake = {}: expected at least 2 cells along each wake branch", s.n_wake);
  if (s.n_normal < 4)
    input_error("WingSpec.n_normal = {}: expected at least 4 cells to the far field", s.n_normal);
  if (s.n_span < 2)
    input_error("WingSpec.n_span = {}: expected at least 2 spanwise cells on the wing", s.n_span);
  if (s.n_tip_closure < 1)
    input_error("WingSpec.n_tip_closure = {}: expected at least 1 cell for the tip closure",
                s.n_tip_closure);
  if (s.n_outboard < 1)
    input_error("WingSpec.n_outboard = {}: expected at least 1 cell outboard of the closed tip",
                s.n_outboard);
  if (!(s.farfield >= 20.0) || !std::isfinite(s.farfield))
    input_error("WingSpec.farfield = {}: expected a section far field of at least 20 root chords",
                s.farfield);
  if (!(s.span_farfield >= 10.0) || !std::isfinite(s.span_farfield))
    input_error(
        "WingSpec.span_farfield = {}: expected an outboard far field at least 10 root chords "
        "beyond the tip",
        s.span_farfield);
  const double h_max = s.farfield / s.n_normal;
  if (!(s.wall_spacing >= 0) || !(s.wall_spacing < h_max))
    input_error(
        "WingSpec.wall_spacing = {}: expected 0 (automatic) or a first-cell height in "
        "(0, farfield/n_normal = {}) local chords",
        s.wall_spacing, h_max);
  // The tip spacing must leave the cells inboard of the closure larger than itself.
  const double uniform = s.semispan / std::max(s.n_span + s.n_tip_closure, 1);
  if (!(s.tip_spacing >= 0) || !(s.tip_spacing < uniform))
    input_error(
        "WingSpec.tip_spacing = {}: expected 0 (automatic) or a spanwise tip cell in "
        "(0, semispan/(n_span + n_tip_closure) = {}) m",
        s.tip_spacing, uniform);
  if (s.smoothing_iterations < 0)
    input_error("WingSpec.smoothing_iterations = {}: expected >= 0", s.smoothing_iterations);
}

WingLayout wing_layout(const WingSpec& s) {
  const double f = refinement_factor(s.refinement);
  WingLayout l;
  l.n_chord = 2 * refined(s.n_chord / 2, f);
  l.n_wake = refined(s.n_wake, f);
  l.nj = refined(s.n_normal, f);
  const int wall_k = refined(s.n_span + s.n_tip_closure, f);
  l.n_tip_closure = f == 1.0 ? s.n_tip_closure : std::max(1, int(std::lround(f * s.n_tip_closure)));
  l.n_span = wall_k - l.n_tip_closure;
  l.n_outboard = refined(s.n_outboard, f);
  l.ni = 2 * l.n_wake + l.n_chord;
  l.nk = wall_k + l.n_outboard;
  l.te_lower = l.n_wake;
  l.te_upper = l.n_wake + l.n_chord;
  l.i_le = l.ni / 2;
  l.k_tip = l.n_span;
  l.k_close = wall_k;
  l.tip_le_x = s.tip_le_x.value_or(sweep_tip_le_x(s));
  l.wall_spacing = s.wall_spacing > 0 ? s.wall_spacing : 4.0 / (double(l.nj) * l.nj);
  // The automatic tip spacing follows the refinement; an explicit one is divided by f.
  l.tip_spacing = s.tip_spacing > 0 ? s.tip_spacing / f : 0.25 * s.semispan / l.n_span;
  return l;
}

Grid make_wing_grid(const WingSpec& spec) {
  validate(spec);
  const WingLayout l = wing_layout(spec);

  // The section grid at unit (root) chord, leading edge at the origin.
  CGridSpec cs;
  cs.airfoil = spec.section;
  cs.sharp_te = true;
  cs.n_airfoil = l.n_chord;
  cs.n_wake = l.n_wake;
  cs.n_normal = l.nj;
  cs.farfield = spec.farfield;
  cs.wall_spacing = l.wall_spacing;
  cs.wake_aspect = spec.wake_aspect;
  cs.smoothing_iterations = spec.smoothing_iterations;
  const Grid section = make_airfoil_cgrid(cs);
  const Block& g2 = section.blocks[0];

  // Where each wall node lands on the closed (zero-thickness) section: at its arc-length fraction
  // of its side from the nose, so that the sheet keeps the surface spacing (the chord station x
  // would crowd the nodes at the nose quadratically); the wake cut stays.
  std::vector<double> x_sheet(l.ni + 1);
  for (int i = 0; i <= l.ni; ++i) x_sheet[i] = at(g2, i, 0).x;
  for (int side : {-1, 1}) {
    const int te = side < 0 ? l.te_lower : l.te_upper;
    std::vector<double> arc(l.ni + 1, 0.0);
    for (int i = l.i_le + side; i != te + side; i += side)
      arc[i] = arc[i - side] + dist(at(g2, i, 0), at(g2, i - side, 0));
    for (int i = l.i_le + side; i != te; i += side) x_sheet[i] = arc[i] / arc[te];
    x_sheet[l.i_le] = 0.0;
    x_sheet[te] = 1.0;
  }

  // Per node of the section plane: the thinning shift of the closed section (decaying away from
  // the wall) and the planform blend.
  const std::size_t np = std::size_t(l.ni + 1) * (l.nj + 1);
  std::vector<Point2> G(np), shift(np);
  std::vector<double> blend(np), blend_span(np);
  for (int j = 0; j <= l.nj; ++j)
    for (int i = 0; i <= l.ni; ++i) {
      const std::size_t n = std::size_t(i) + std::size_t(l.ni + 1) * j;
      const Point2 p = at(g2, i, j), w = at(g2, i, 0);
      G[n] = p;
      const double delta = dist(p, w) / kThinning;
      const double thin = delta < 1 ? (1 - delta) * (1 - delta) : 0.0;
      shift[n] = {thin * (x_sheet[i] - w.x), thin * -w.y};
      const double d = chord_segment_distance(p.x, p.y);
      blend[n] = planform_blend(d, spec.farfield);
      blend_span[n] = span_blend(d, spec.farfield);
    }

  const std::vector<double> z = span_nodes(spec, l);
  // span_relax: the far field's nodes, uniform from the root to the outboard far field.
  std::vector<double> z_far = z;
  if (spec.span_relax)
    for (int k = 1; k < l.nk; ++k) z_far[k] = z[l.nk] * k / l.nk;
  const std::vector<double> s = thickness_scale(l, z);
  const double cr = spec.root_chord;

  Grid g;
  Block blk;
  blk.name = "wing_block";  // distinct from the patch names (CGNS families and zones share a base)
  blk.cells = {l.ni, l.nj, l.nk};
  blk.nodes.resize(np * (l.nk + 1));
  for (int k = 0; k <= l.nk; ++k) {
    const double t = std::min(z[k] / spec.semispan, 1.0);
    const double x_le = l.tip_le_x / cr * t;  // root chords
    const double chord = (cr + (spec.tip_chord - cr) * t) / cr;
    for (int j = 0; j <= l.nj; ++j)
      for (int i = 0; i <= l.ni; ++i) {
        const std::size_t n = std::size_t(i) + std::size_t(l.ni + 1) * j;
        Point2 p = G[n];
        if (s[k] < 1) p = {p.x + (1 - s[k]) * shift[n].x, p.y + (1 - s[k]) * shift[n].y};
        if (j == 0 && s[k] == 0) p = {x_sheet[i], 0.0};  // the sheet: exactly the chord line
        const double b = blend[n], c_b = b * chord + (1 - b);
        const double bz = blend_span[n];
        const double zn = spec.span_relax && bz < 1 ? z[k] + (1 - bz) * (z_far[k] - z[k]) : z[k];
        blk.node(i, j, k) = {cr * (x_le * b + c_b * p.x), cr * (c_b * p.y), zn};
      }
    // Bit-exact mirror symmetry: the upper half is the mirror image of the lower half, so that
    // the wake-cut and tip-sheet nodes coincide bit for bit (and +0, never −0, on the axis).
    for (int j = 0; j <= l.nj; ++j) {
      for (int i = 0; i < l.i_le; ++i) {
        const Vec3 a = blk.node(i, j, k);
        blk.node(l.ni - i, j, k) = {a.x, a.y == 0 ? 0.0 : -a.y, a.z};
      }
      blk.node(l.i_le, j, k).y = 0.0;
    }
  }
  check_volumes(blk, spec);
  g.blocks.push_back(std::move(blk));
  add_topology(g, l);
  return g;
}

WingGridQuality measure_wing_grid(const Grid& grid, const WingSpec& spec) {
  const Block& b = grid.blocks.at(0);
  const WingLayout l = wing_layout(spec);
  const int ni = b.cells.i, nj = b.cells.j, nk = b.cells.k;
  WingGridQuality q;
  std::vector<double> vol(std::size_t(ni) * nj * nk);
  auto v = [&](int i, int j, int k) -> double& {
    return vol[std::size_t(i) + std::size_t(ni) * (j + std::size_t(nj) * k)];
  };
  q.min_volume = 1e300;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        Vec3 x[8];
        for (int c = 0; c < 8; ++c) x[c] = b.node(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
        v(i, j, k) = hex_volume(x);
        q.min_volume = std::min(q.min_volume, v(i, j, k));
        q.max_volume = std::max(q.max_volume, v(i, j, k));
        for (int d = 0; d < 3; ++d) {
          Index3 hi{i, j, k};
          hi[d] += 1;
          const double a0 = norm(face_area(b, d, {i, j, k})), a1 = norm(face_area(b, d, hi));
          q.max_face_area_ratio =
              std::max(q.max_face_area_ratio, std::max(a0, a1) / std::min(a0, a1));
        }
      }
  auto ratio = [](double x, double y) { return std::max(x, y) / std::min(x, y); };
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        if (i + 1 < ni)
          q.max_volume_ratio = std::max(q.max_volume_ratio, ratio(v(i, j, k), v(i + 1, j, k)));
        if (j + 1 < nj)
          q.max_volume_ratio = std::max(q.max_volume_ratio, ratio(v(i, j, k), v(i, j + 1, k)));
        if (k + 1 < nk)
          q.max_volume_ratio = std::max(q.max_volume_ratio, ratio(v(i, j, k), v(i, j, k + 1)));
      }
  for (int k = 0; k < nk; ++k)  // across the wake cut and the tip sheet
    for (int i = 0; i < l.i_le; ++i)
      if (i < l.te_lower || k >= l.k_close)
        q.max_volume_ratio = std::max(q.max_volume_ratio, ratio(v(i, 0, k), v(ni - 1 - i, 0, k)));

  q.min_wall_angle_deg = 90;
  for (int k = 0; k <= l.k_tip; ++k)
    for (int i = l.te_lower + 1; i < l.te_upper; ++i) {
      const Vec3 ti = b.node(i + 1, 0, k) - b.node(i - 1, 0, k);
      const Vec3 tk = b.node(i, 0, k + 1) - b.node(i, 0, std::max(k - 1, 0));
      const Vec3 n = cross(ti, tk), e = b.node(i, 1, k) - b.node(i, 0, k);
      const double sine = std::abs(dot(n, e)) / (norm(n) * norm(e));
      q.min_wall_angle_deg =
          std::min(q.min_wall_angle_deg, std::asin(std::min(sine, 1.0)) * 180 / kPi);
    }
  q.tip_spacing = b.node(l.i_le, 0, l.k_tip).z - b.node(l.i_le, 0, l.k_tip - 1).z;
  for (int k = 0; k < l.k_close; ++k) {
    const double h = b.node(l.i_le, 0, k + 1).z - b.node(l.i_le, 0, k).z;
    if (k < l.k_tip) q.largest_span_cell = std::max(q.largest_span_cell, h);
    if (k > 0) {
      const double h0 = b.node(l.i_le, 0, k).z - b.node(l.i_le, 0, k - 1).z;
      q.max_span_growth = std::max(q.max_span_growth, std::max(h / h0, h0 / h));
    }
  }
  const int k1 = std::min(l.k_close + 2, nk);
  q.outboard_ratio = (b.node(l.i_le, 0, k1).z - b.node(l.i_le, 0, k1 - 1).z) /
                     (b.node(l.i_le, 0, k1 - 1).z - b.node(l.i_le, 0, k1 - 2).z);
  return q;
}

}  // namespace sg::gridgen
