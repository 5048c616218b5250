#include "gridgen/distribution.hpp"

#include <cmath>

#include "core/error.hpp"

namespace sg::gridgen {

namespace {

// Length of a geometric distribution with growth e^q: first·(e^{nq} − 1)/(e^q − 1), written
// with expm1 so that it is accurate near q = 0 (uniform spacing, length n·first).
double geometric_length(int n, double first, double q) {
  if (std::abs(q) < 1e-14) return first * n;
  return first * std::expm1(n * q) / std::expm1(q);
}

// x from sinh(x)/x = b (b > 1) or sin(x)/x = b (b < 1), by bisection on a bracket that is
// valid for every b: sinh(x)/x grows monotonically, sin(x)/x falls monotonically on (0, π).
double vinokur_delta(double b, bool hyperbolic) {
  double lo = 1e-12, hi = hyperbolic ? 1.0 : 3.14159265358979;
  if (hyperbolic)
    while (std::sinh(hi) / hi < b) hi *= 2;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double f = hyperbolic ? std::sinh(mid) / mid - b : std::sin(mid) / mid - b;
    if ((f < 0) == hyperbolic)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double geometric_ratio(int n, double total, double first) {
  SG_ASSERT(n >= 1 && total > 0 && first > 0);
  // The length is monotone in q = ln r: bracket, then bisect.
  double lo = -1, hi = 1;
  while (geometric_length(n, first, lo) > total) lo *= 2;
  while (geometric_length(n, first, hi) < total) hi *= 2;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (geometric_length(n, first, mid) < total)
      lo = mid;
    else
      hi = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

std::vector<double> geometric_distribution(int n, double total, double first) {
  const double r = geometric_ratio(n, total, first);
  std::vector<double> s(n + 1, 0.0);
  double h = first;
  for (int k = 0; k < n; ++k, h *= r) s[k + 1] = s[k] + h;
  // Rescale the round-off away so that the last node is exactly `total`.
  const double scale = total / s[n];
  for (int k = 1; k < n; ++k) s[k] *= scale;
  s[n] = total;
  return s;
}

std::vector<double> vinokur_distribution(int n, double ds0, double ds1) {
  SG_ASSERT(n >= 1 && ds0 > 0 && ds1 > 0);
  std::vector<double> s(n + 1);
  // u(ξ) is symmetric about ξ = 1/2 with end slopes δ/(n sinh δ); s = u/(A + (1 − A)u) with
  // A = √(ds1/ds0) shifts it so that ds/dξ = ds0 at 0 and ds1 at 1 (times 1/n per cell).
  const double a = std::sqrt(ds1 / ds0);
  const double b = 1.0 / (n * std::sqrt(ds0 * ds1));
  const bool hyperbolic = b > 1.0;
  const bool uniform = std::abs(b - 1.0) < 1e-6;
  const double delta = uniform ? 0.0 : vinokur_delta(b, hyperbolic);
  for (int k = 0; k <= n; ++k) {
    const double xi = double(k) / n;
    double u = xi;
    if (!uniform && hyperbolic)
      u = 0.5 * (1 + std::tanh(delta * (xi - 0.5)) / std::tanh(0.5 * delta));
    else if (!uniform)
      u = 0.5 * (1 + std::tan(delta * (xi - 0.5)) / std::tan(0.5 * delta));
    s[k] = u / (a + (1 - a) * u);
  }
  s[0] = 0;
  s[n] = 1;
  return s;
}

}  // namespace sg::gridgen
