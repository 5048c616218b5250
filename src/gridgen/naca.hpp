// NACA section geometry for the built-in grid generator: 4-digit sections (camber line and the
// classical thickness equation, blunt or Vassberg–Jameson sharp trailing edge) and the NACA 65A00x
// sections (tabulated 65A004 thickness, spline-interpolated and scaled). Unit chord, leading edge
// at (0,0), trailing edge at (1,0).
#pragma once
#include <string>

namespace sg::gridgen {

// A point of the (x, y) plane; the generator works in 2D and extrudes at the end.
struct Point2 {
  double x = 0, y = 0;
};

enum class NacaFamily { FourDigit, Series65A };

struct NacaSection {
  NacaFamily family = NacaFamily::FourDigit;
  std::string name = "0012";
  double max_camber = 0;    // m, fraction of chord (4-digit first digit / 100)
  double camber_pos = 0;    // p, fraction of chord (4-digit second digit / 10)
  double thickness = 0.12;  // t, fraction of chord
  bool sharp_te = true;     // 4-digit only; 65A sections are always closed (see naca.cpp)

  bool symmetric() const { return max_camber == 0; }
  // Half-thickness y_t(x) measured normal to the camber line, x in [0, 1] (clamped).
  double half_thickness(double x) const;
  // Camber line y_c(x) and its slope dy_c/dx, x in [0, 1] (clamped).
  double camber(double x) const;
  double camber_slope(double x) const;
  // Surface point at chord station x: thickness laid off normal to the camber line,
  // (x ∓ y_t sin θ, y_c ± y_t cos θ) with tan θ = dy_c/dx (upper sign for the upper surface).
  Point2 surface(double x, bool upper) const;
  // Leading-edge radius, from the thickness near x = 0: y_t² ≈ 2 r x.
  double le_radius() const;
};

// Parses "0012", "2412", ... (NACA 4-digit) or "65A004", "65A006", ... (NACA 65A0xx, xx the
// thickness in percent, 1..12). Throws sg::InputError naming CGridSpec::airfoil otherwise.
NacaSection parse_naca(const std::string& airfoil, bool sharp_te);

// Half-thickness y_t(x) of the named section (see NacaSection::half_thickness).
double naca_half_thickness(const std::string& airfoil, bool sharp_te, double x);
// Camber line y_c(x) of the named section (zero for symmetric and 65A sections).
double naca_camber(const std::string& airfoil, double x);

// The Vassberg & Jameson (2010) chord of the 4-digit thickness equation: the root of
// 0.2969√x − 0.1260x − 0.3516x² + 0.2843x³ − 0.1015x⁴ near x = 1.00893.
double naca4_closing_chord();

}  // namespace sg::gridgen
