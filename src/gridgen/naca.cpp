#include "gridgen/naca.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include "core/error.hpp"

namespace sg::gridgen {

namespace {

// Classical NACA 4-digit thickness polynomial for t = 0.2 (so y_t = 5t·poly(x)), Abbott &
// von Doenhoff, Theory of Wing Sections, eq. 6.2. It leaves a blunt trailing edge
// (poly(1) = 0.0021, y_t(1) = 0.00126 for t = 0.12) and closes at x ≈ 1.00893.
double naca4_poly(double x) {
  return 0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x -
         0.1015 * x * x * x * x;
}

double naca4_poly_slope(double x) {
  return 0.5 * 0.2969 / std::sqrt(x) - 0.1260 - 2 * 0.3516 * x + 3 * 0.2843 * x * x -
         4 * 0.1015 * x * x * x;
}

// NACA 65A004 half-thickness in fractions of the chord at 26 stations, AGARD-R-765 (Yates,
// AGARD 445.6 wing, "weakened model 3" section) as transcribed in SDPMflut and in the ZONA deck of
// pyNastran (copied to data/naca65a004_ordinates.csv). The two transcriptions differ
// only at 25 % (0.01788 vs 0.01789) and at the trailing edge, where AGARD-R-765 lists 0.00009
// (a 0.018 %c thick edge) and ZONA 0. We close the edge (y = 0 at x = 1): a 0.00018 chord base
// could not be resolved by any practical C grid and changes no aerodynamic quantity of interest.
constexpr std::array<double, 26> k65x = {
    0,    0.005, 0.0075, 0.0125, 0.025, 0.05, 0.075, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35,
    0.40, 0.45,  0.50,   0.55,   0.60,  0.65, 0.70,  0.75, 0.80, 0.85, 0.90, 0.95, 1.0};
constexpr std::array<double, 26> k65y = {
    0,       0.00304, 0.00368, 0.00469, 0.00647, 0.00875, 0.01059, 0.01213, 0.01459,
    0.01645, 0.01788, 0.01892, 0.01962, 0.01997, 0.01996, 0.01954, 0.01868, 0.01743,
    0.01586, 0.01402, 0.01195, 0.00967, 0.00729, 0.00490, 0.00250, 0};

// Natural cubic spline of the 65A004 half-thickness in s = √x. Near the leading edge
// y ≈ √(2 r x) = √(2r)·s, so y(s) is smooth (nearly linear) where y(x) has a square-root
// singularity; the natural end condition y''(0) = 0 matches that linear start.
class Spline65A {
 public:
  Spline65A() {
    constexpr int n = int(k65x.size());
    for (int k = 0; k < n; ++k) s_[k] = std::sqrt(k65x[k]);
    // Tridiagonal system for the second derivatives m_k (m_0 = m_{n-1} = 0), Thomas algorithm.
    std::array<double, 26> c{}, d{};
    for (int k = 1; k < n - 1; ++k) {
      const double h0 = s_[k] - s_[k - 1], h1 = s_[k + 1] - s_[k];
      const double rhs = 6 * ((k65y[k + 1] - k65y[k]) / h1 - (k65y[k] - k65y[k - 1]) / h0);
      const double diag = 2 * (h0 + h1) - h0 * c[k - 1];
      c[k] = h1 / diag;
      d[k] = (rhs - h0 * d[k - 1]) / diag;
    }
    m_[n - 1] = 0;
    for (int k = n - 2; k >= 1; --k) m_[k] = d[k] - c[k] * m_[k + 1];
    m_[0] = 0;
  }

  double operator()(double s) const {
    const int n = int(s_.size());
    const int k =
        std::clamp(int(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1, 0, n - 2);
    const double h = s_[k + 1] - s_[k];
    const double a = (s_[k + 1] - s) / h, b = (s - s_[k]) / h;
    return a * k65y[k] + b * k65y[k + 1] +
           ((a * a * a - a) * m_[k] + (b * b * b - b) * m_[k + 1]) * h * h / 6;
  }

 private:
  std::array<double, 26> s_{}, m_{};
};

const Spline65A& spline_65a() {
  static const Spline65A spline;
  return spline;
}

[[noreturn]] void bad_name(const std::string& airfoil, const std::string& why) {
  input_error(
      "CGridSpec.airfoil '{}': {}; expected NACA 4-digit like \"0012\", \"2412\" or "
      "NACA 65A0xx like \"65A004\"",
      airfoil, why);
}

}  // namespace

double naca4_closing_chord() {
  // Newton on poly(c) = 0 from c = 1 (poly is decreasing there): converges in a few steps.
  static const double c0 = [] {
    double c = 1.0;
    for (int it = 0; it < 50; ++it) {
      const double dc = naca4_poly(c) / naca4_poly_slope(c);
      c -= dc;
      if (std::abs(dc) < 1e-16) break;
    }
    return c;
  }();
  return c0;
}

NacaSection parse_naca(const std::string& airfoil, bool sharp_te) {
  NacaSection s;
  s.name = airfoil;
  s.sharp_te = sharp_te;
  auto digit = [&](std::size_t k) { return std::isdigit(static_cast<unsigned char>(airfoil[k])); };
  if (airfoil.size() == 4 && digit(0) && digit(1) && digit(2) && digit(3)) {
    s.family = NacaFamily::FourDigit;
    s.max_camber = (airfoil[0] - '0') / 100.0;
    s.camber_pos = (airfoil[1] - '0') / 10.0;
    s.thickness = std::stoi(airfoil.substr(2)) / 100.0;
    if (s.thickness <= 0) bad_name(airfoil, "zero thickness");
    if (s.max_camber > 0 && s.camber_pos == 0)
      bad_name(airfoil, "cambered section with camber position 0");
    if (s.max_camber == 0 && s.camber_pos != 0)
      bad_name(airfoil, "symmetric section with a camber position digit");
    return s;
  }
  if (airfoil.size() == 6 && airfoil.substr(0, 2) == "65" &&
      (airfoil[2] == 'A' || airfoil[2] == 'a') && airfoil[3] == '0' && digit(4) && digit(5)) {
    s.family = NacaFamily::Series65A;
    s.sharp_te = true;
    s.thickness = std::stoi(airfoil.substr(4)) / 100.0;
    if (s.thickness <= 0 || s.thickness > 0.12)
      bad_name(airfoil, "65A thickness must be 1..12 percent");
    return s;
  }
  bad_name(airfoil, "unknown section");
}

double NacaSection::half_thickness(double x) const {
  x = std::clamp(x, 0.0, 1.0);
  if (family == NacaFamily::Series65A) {
    // Thinner and thicker members of the family: the 65A004 ordinates scaled by t/0.04 (the
    // 6-series thickness forms scale nearly linearly; exact for 65A004).
    return spline_65a()(std::sqrt(x)) * (thickness / 0.04);
  }
  if (!sharp_te) return 5 * thickness * naca4_poly(x);
  // Vassberg & Jameson: the thickness equation run to its closing chord c0 and scaled back to unit
  // chord, y(x) = y_t(c0 x) / c0. Exactly closed at x = 1 by construction (poly(c0) = 0 up to
  // round-off, set to zero here so the two surfaces meet in one point).
  if (x >= 1.0) return 0.0;
  const double c0 = naca4_closing_chord();
  return 5 * thickness * naca4_poly(c0 * x) / c0;
}

double NacaSection::camber(double x) const {
  if (max_camber == 0) return 0;
  x = std::clamp(x, 0.0, 1.0);
  const double m = max_camber, p = camber_pos;
  // Abbott & von Doenhoff eq. 6.4: two parabolic arcs meeting at (p, m).
  if (x < p) return m / (p * p) * (2 * p * x - x * x);
  return m / ((1 - p) * (1 - p)) * ((1 - 2 * p) + 2 * p * x - x * x);
}

double NacaSection::camber_slope(double x) const {
  if (max_camber == 0) return 0;
  x = std::clamp(x, 0.0, 1.0);
  const double m = max_camber, p = camber_pos;
  if (x < p) return 2 * m / (p * p) * (p - x);
  return 2 * m / ((1 - p) * (1 - p)) * (p - x);
}

Point2 NacaSection::surface(double x, bool upper) const {
  const double yt = half_thickness(x);
  if (max_camber == 0) return {std::clamp(x, 0.0, 1.0), upper ? yt : -yt};
  const double yc = camber(x), theta = std::atan(camber_slope(x));
  const double sx = yt * std::sin(theta), cy = yt * std::cos(theta);
  x = std::clamp(x, 0.0, 1.0);
  return upper ? Point2{x - sx, yc + cy} : Point2{x + sx, yc - cy};
}

double NacaSection::le_radius() const {
  // y_t ≈ √(2 r x) near the nose: r = y_t(x)² / (2x) for a small x (relative error ~ √x).
  constexpr double xs = 1e-10;
  const double y = half_thickness(xs);
  return y * y / (2 * xs);
}

double naca_half_thickness(const std::string& airfoil, bool sharp_te, double x) {
  return parse_naca(airfoil, sharp_te).half_thickness(x);
}

double naca_camber(const std::string& airfoil, double x) {
  return parse_naca(airfoil, true).camber(x);
}

}  // namespace sg::gridgen
