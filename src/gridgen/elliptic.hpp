// Elliptic (Poisson) grid smoother on a 2D structured node array with fixed boundary nodes.
//
//   α (r_ξξ + φ r_ξ) − 2β r_ξη + γ (r_ηη + ψ r_η) + γ F = 0,
//   α = |r_η|², β = r_ξ·r_η, γ = |r_ξ|²   (Thompson, Warsi & Mastin, Numerical Grid Generation)
//
// φ, ψ: control functions computed from the initial grid so that it solves the equations exactly
// (with F = 0): α φ r_ξ + γ ψ r_η = −(α r_ξξ − 2β r_ξη + γ r_ηη), a 2×2 solve per node (the
// "inverse" or Spekreijse-type sources). The smoother therefore keeps the designed spacings and
// line shapes of the algebraic grid everywhere the wall sources do not reach.
// F: wall sources (Sorenson-type decay, Hilgenstock-type feedback) on the first layers next to
//   j = 0, F_ij = e^{−a(j−1)} h_i (f_t t_i + f_n n_i), t, n the wall tangent (bisector of the two
//   wall segments) and normal, h_i the current first spacing; f_t, f_n are integrated every sweep
//   from the lean of the first j edge and from the first-cell height error, until the first edge
//   is normal to the wall with the target height. Only the layers those sources reach
//   (e^{−a(j−1)} > 1e−7, plus 4) are relaxed.
// Solved by red-black line relaxation, j lines then i lines, each a tridiagonal solve: the result
// does not depend on the thread count. A node moves by at most a quarter of its shortest edge per
// sweep (a safeguard while the wall sources build up).
#pragma once
#include <complex>
#include <functional>
#include <vector>

namespace sg::gridgen {

using cplx = std::complex<double>;

// Nodes (ni+1)×(nj+1), i fastest, as points of the complex plane.
struct NodeArray2 {
  int ni = 0, nj = 0;
  std::vector<cplx> p;

  NodeArray2() = default;
  NodeArray2(int ni_, int nj_) : ni(ni_), nj(nj_), p(std::size_t(ni_ + 1) * (nj_ + 1)) {}
  cplx& operator()(int i, int j) { return p[std::size_t(i) + std::size_t(ni + 1) * j]; }
  const cplx& operator()(int i, int j) const { return p[std::size_t(i) + std::size_t(ni + 1) * j]; }
};

struct EllipticControls {
  int iterations = 300;
  double decay = 0.3;       // a in e^{−a(j−1)}: the wall sources act on the first ~15 layers
  double gain = 0.15;       // feedback gain per sweep
  double max_source = 4.0;  // bound on |f_t|, |f_n|
  double tolerance = 1e-3;  // stop when the largest node move of a sweep is below this
                            // fraction of the node's shortest edge, and the wall targets
  double wall_tolerance = 1e-4;  // are met: |cos| of the first-edge lean and |ln(h/h_target)|
};

// ln(h/h_target) for the first cell at wall node i, given its nodes j = 0 and j = 1 (in the
// smoothing plane); lets the caller measure the height in another plane.
using SpacingError = std::function<double(int i, cplx r0, cplx r1)>;

struct EllipticReport {
  int iterations = 0;
  double last_change = 0;        // largest relative node move in the last sweep
  double max_lean = 0;           // largest |cos| between the first j edge and the wall tangent
  double max_spacing_error = 0;  // largest |ln(h/h_target)| at the wall
};

// Smooths the interior nodes of r; the nodes of the four boundaries and the columns i with
// frozen[i] are not moved. Wall sources act for wall nodes i with wall[i] true (j = 0 row; the
// others get F = 0).
EllipticReport smooth_elliptic(NodeArray2& r, const std::vector<bool>& wall,
                               const std::vector<bool>& frozen, const EllipticControls& c,
                               const SpacingError& spacing_error);

}  // namespace sg::gridgen
