#include "gridgen/elliptic.hpp"

#include <algorithm>
#include <cmath>

#include "par/dispatch.hpp"

namespace sg::gridgen {

namespace {

double cross(cplx a, cplx b) {
  return a.real() * b.imag() - a.imag() * b.real();
}

// Central differences of the grid equations at an interior node.
struct Stencil {
  cplx rxi, reta, cross;      // r_ξ, r_η, r_ξη
  double alpha, beta, gamma;  // |r_η|², r_ξ·r_η, |r_ξ|²
};

inline Stencil stencil(const NodeArray2& r, int i, int j) {
  Stencil s;
  s.rxi = 0.5 * (r(i + 1, j) - r(i - 1, j));
  s.reta = 0.5 * (r(i, j + 1) - r(i, j - 1));
  s.cross = 0.25 * (r(i + 1, j + 1) - r(i + 1, j - 1) - r(i - 1, j + 1) + r(i - 1, j - 1));
  s.alpha = std::norm(s.reta);
  s.beta = std::real(std::conj(s.rxi) * s.reta);
  s.gamma = std::norm(s.rxi);
  return s;
}

// Thomas algorithm for a_k x_{k−1} + b_k x_k + c_k x_{k+1} = d_k (a_0 = c_{n−1} = 0), real
// coefficients and complex right-hand sides; the result overwrites d.
void solve_tridiagonal(std::vector<double>& a, std::vector<double>& b, std::vector<double>& c,
                       std::vector<cplx>& d) {
  const int n = int(d.size());
  for (int k = 1; k < n; ++k) {
    const double m = a[k] / b[k - 1];
    b[k] -= m * c[k - 1];
    d[k] -= m * d[k - 1];
  }
  d[n - 1] /= b[n - 1];
  for (int k = n - 2; k >= 0; --k) d[k] = (d[k] - c[k] * d[k + 1]) / b[k];
}

struct LineScratch {
  std::vector<double> a, b, c;
  std::vector<cplx> d;
  void resize(int n) {
    a.resize(n);
    b.resize(n);
    c.resize(n);
    d.resize(n);
  }
};

// Number of lines first, first + 2, … up to last.
int line_count(int first, int last) {
  return first > last ? 0 : (last - first) / 2 + 1;
}

// Sources are split into a part |φ| ≤ 1.8 kept in the line operator (its off-diagonal
// coefficients γ(1 ± ψ/2) stay positive) and the rest, lagged on the right-hand side.
constexpr double kImplicitLimit = 1.8;
constexpr double kMaxMove = 0.25;
constexpr long kParallelNodes = 1L << 18;

class Smoother {
 public:
  Smoother(NodeArray2& r, const std::vector<bool>& wall, const std::vector<bool>& frozen,
           const EllipticControls& c)
      : r_(r),
        wall_(wall),
        frozen_(frozen),
        c_(c),
        phi_(r.p.size(), 0.0),
        psi_(r.p.size(), 0.0),
        tangent_(r.ni + 1),
        normal_(r.ni + 1),
        ft_(r.ni + 1, 0.0),
        fn_(r.ni + 1, 0.0),
        source_(r.ni + 1),
        decay_(r.nj + 1),
        change_(std::max(r.ni, r.nj) + 1, 0.0) {
    const int ni = r.ni, nj = r.nj;
    // Inverse sources: the φ, ψ for which the initial grid satisfies the grid equations,
    //   α φ r_ξ + γ ψ r_η = −(α r_ξξ − 2β r_ξη + γ r_ηη) =: −L,
    // solved by Cramer's rule (J = r_ξ × r_η): φ = −(L × r_η)/(αJ), ψ = −(r_ξ × L)/(γJ).
    for (int j = 1; j < nj; ++j)
      for (int i = 1; i < ni; ++i) {
        const Stencil s = stencil(r, i, j);
        const cplx rxixi = r(i + 1, j) - 2.0 * r(i, j) + r(i - 1, j);
        const cplx retaeta = r(i, j + 1) - 2.0 * r(i, j) + r(i, j - 1);
        const cplx l = s.alpha * rxixi - 2 * s.beta * s.cross + s.gamma * retaeta;
        const double jac = cross(s.rxi, s.reta);
        phi_[index(i, j)] = -cross(l, s.reta) / (s.alpha * jac);
        psi_[index(i, j)] = -cross(s.rxi, l) / (s.gamma * jac);
      }
    // Wall tangent: bisector of the two adjacent wall segments (well defined at corners too);
    // the normal is the tangent turned by +90°, into the grid since i×j = +z.
    for (int i = 1; i < ni; ++i) {
      const cplx up = r(i + 1, 0) - r(i, 0), um = r(i, 0) - r(i - 1, 0);
      const cplx t = up / std::abs(up) + um / std::abs(um);
      tangent_[i] = t / std::abs(t);
      normal_[i] = cplx(0, 1) * tangent_[i];
    }
    // Decay of the wall sources, e^{−a(j−1)} in the layer index (Sorenson-type).
    for (int j = 1; j <= nj; ++j) decay_[j] = std::exp(-c.decay * (j - 1));
    // Only the layers the wall sources reach are relaxed: further out the initial grid is a
    // solution and stays one up to the (decaying) influence of the wall corrections.
    band_ = nj - 1;
    for (int j = 1; j < nj; ++j)
      if (decay_[j] < 1e-7) {
        band_ = std::min(nj - 1, j + 4);
        break;
      }
  }

  EllipticReport run(const SpacingError& spacing_error) {
    EllipticReport rep;
    update_sources(spacing_error, rep, false);
    for (int it = 0; it < c_.iterations; ++it) {
      double change = sweep_columns();
      change = std::max(change, sweep_rows());
      update_sources(spacing_error, rep, true);
      rep.iterations = it + 1;
      rep.last_change = change;
      if (change < c_.tolerance && rep.max_lean < c_.wall_tolerance &&
          rep.max_spacing_error < c_.wall_tolerance)
        break;
    }
    return rep;
  }

 private:
  std::size_t index(int i, int j) const { return std::size_t(i) + std::size_t(r_.ni + 1) * j; }

  // Wall sources F_i = h_i (f_t t + f_n n) from the integrated lean and height errors.
  void update_sources(const SpacingError& spacing_error, EllipticReport& rep, bool integrate) {
    rep.max_lean = rep.max_spacing_error = 0;
    for (int i = 1; i < r_.ni; ++i) {
      if (!wall_[i]) {
        source_[i] = 0;
        continue;
      }
      const cplx e = r_(i, 1) - r_(i, 0);
      const double h = std::abs(e);
      const double lean = std::real(std::conj(tangent_[i]) * e) / h;  // cos(angle to tangent)
      const double err = spacing_error(i, r_(i, 0), r_(i, 1));
      if (integrate) {
        // A source F at the first interior node moves it by about F/2 (the j operator is
        // γ(r₊ − 2r + r₋)): f_t = −2·lean and f_n = −2·ln(h/h*) would cancel the errors at
        // once; the gain spreads that over several sweeps.
        ft_[i] = std::clamp(ft_[i] - 2 * c_.gain * lean, -c_.max_source, c_.max_source);
        fn_[i] = std::clamp(fn_[i] - 2 * c_.gain * err, -c_.max_source, c_.max_source);
      }
      source_[i] = h * (ft_[i] * tangent_[i] + fn_[i] * normal_[i]);
      rep.max_lean = std::max(rep.max_lean, std::abs(lean));
      rep.max_spacing_error = std::max(rep.max_spacing_error, std::abs(err));
    }
  }

  // Right-hand side terms shared by both line directions: cross derivative, the lagged parts of
  // the sources and the wall source.
  cplx explicit_terms(const Stencil& s, double phi, double psi, int i, int j) const {
    const double phi_lag = phi - std::clamp(phi, -kImplicitLimit, kImplicitLimit);
    const double psi_lag = psi - std::clamp(psi, -kImplicitLimit, kImplicitLimit);
    return 2 * s.beta * s.cross - s.alpha * phi_lag * s.rxi - s.gamma * psi_lag * s.reta -
           s.gamma * decay_[j] * source_[i];
  }

  // Moves node (i, j) towards `target`, by at most a quarter of its shortest edge: a safeguard
  // that keeps cells from folding while the wall sources build up. Returns the move relative to
  // the shortest edge.
  double move(int i, int j, cplx target) {
    const cplx p = r_(i, j);
    const double h = std::min({std::abs(r_(i + 1, j) - p), std::abs(r_(i - 1, j) - p),
                               std::abs(r_(i, j + 1) - p), std::abs(r_(i, j - 1) - p)});
    cplx d = target - p;
    const double len = std::abs(d);
    if (len > kMaxMove * h) d *= kMaxMove * h / len;
    r_(i, j) = p + d;
    return len / h;
  }

  // Relaxes column i (a j line): returns the largest node move relative to the local spacing.
  double relax_column(int i, LineScratch& ls) {
    if (frozen_[i]) return 0.0;
    const int n = band_;
    ls.resize(n);
    for (int j = 1; j <= n; ++j) {
      const Stencil s = stencil(r_, i, j);
      const double phi = phi_[index(i, j)], psi = psi_[index(i, j)];
      const double pi = std::clamp(phi, -kImplicitLimit, kImplicitLimit);
      const double ps = std::clamp(psi, -kImplicitLimit, kImplicitLimit);
      const int k = j - 1;
      ls.a[k] = s.gamma * (1 - 0.5 * ps);
      ls.c[k] = s.gamma * (1 + 0.5 * ps);
      ls.b[k] = -2 * (s.alpha + s.gamma);
      ls.d[k] = -s.alpha * ((1 + 0.5 * pi) * r_(i + 1, j) + (1 - 0.5 * pi) * r_(i - 1, j)) +
                explicit_terms(s, phi, psi, i, j);
    }
    ls.d[0] -= ls.a[0] * r_(i, 0);
    ls.a[0] = 0;
    ls.d[n - 1] -= ls.c[n - 1] * r_(i, n + 1);
    ls.c[n - 1] = 0;
    solve_tridiagonal(ls.a, ls.b, ls.c, ls.d);
    double change = 0;
    for (int j = 1; j <= n; ++j) change = std::max(change, move(i, j, ls.d[j - 1]));
    return change;
  }

  // Relaxes row j (an i line).
  double relax_row(int j, LineScratch& ls) {
    const int n = r_.ni - 1;
    ls.resize(n);
    for (int i = 1; i <= n; ++i) {
      const Stencil s = stencil(r_, i, j);
      const double phi = phi_[index(i, j)], psi = psi_[index(i, j)];
      const double pi = std::clamp(phi, -kImplicitLimit, kImplicitLimit);
      const double ps = std::clamp(psi, -kImplicitLimit, kImplicitLimit);
      const int k = i - 1;
      ls.a[k] = s.alpha * (1 - 0.5 * pi);
      ls.c[k] = s.alpha * (1 + 0.5 * pi);
      ls.b[k] = -2 * (s.alpha + s.gamma);
      ls.d[k] = -s.gamma * ((1 + 0.5 * ps) * r_(i, j + 1) + (1 - 0.5 * ps) * r_(i, j - 1)) +
                explicit_terms(s, phi, psi, i, j);
      if (frozen_[i]) {
        ls.a[k] = ls.c[k] = 0;
        ls.b[k] = 1;
        ls.d[k] = r_(i, j);
      }
    }
    ls.d[0] -= ls.a[0] * r_(0, j);
    ls.a[0] = 0;
    ls.d[n - 1] -= ls.c[n - 1] * r_(r_.ni, j);
    ls.c[n - 1] = 0;
    solve_tridiagonal(ls.a, ls.b, ls.c, ls.d);
    double change = 0;
    for (int i = 1; i <= n; ++i) change = std::max(change, move(i, j, ls.d[i - 1]));
    return change;
  }

  // Red-black ordering: lines of one parity only read lines of the other, so each half sweep is
  // a set of independent tridiagonal solves and the result does not depend on the thread count.
  // Threads are used only for large half sweeps: for the band-limited sweeps of airfoil grids a
  // parallel region costs more than it saves, and far more on a loaded machine.
  template <class F>
  static void for_lines(int count, long nodes_per_line, F&& f) {
    if (long(count) * nodes_per_line >= kParallelNodes) {
      par::for_lines(count, long(count) * nodes_per_line, f);
    } else {
      for (int l = 0; l < count; ++l) f(l);
    }
  }

  double sweep_columns() {
    for (int first = 1; first <= 2; ++first)
      for_lines(line_count(first, r_.ni - 1), band_, [&](int l) {
        thread_local LineScratch ls;
        const int i = first + 2 * l;
        change_[i] = relax_column(i, ls);
      });
    return *std::max_element(change_.begin() + 1, change_.begin() + r_.ni);
  }

  double sweep_rows() {
    for (int first = 1; first <= 2; ++first)
      for_lines(line_count(first, band_), r_.ni, [&](int l) {
        thread_local LineScratch ls;
        const int j = first + 2 * l;
        change_[j] = relax_row(j, ls);
      });
    return *std::max_element(change_.begin() + 1, change_.begin() + band_ + 1);
  }

  NodeArray2& r_;
  const std::vector<bool>& wall_;
  const std::vector<bool>& frozen_;
  EllipticControls c_;
  std::vector<double> phi_, psi_;
  std::vector<cplx> tangent_, normal_;
  std::vector<double> ft_, fn_;
  std::vector<cplx> source_;
  std::vector<double> decay_;
  std::vector<double> change_;
  int band_ = 1;  // rows 1..band_ are relaxed
};

}  // namespace

EllipticReport smooth_elliptic(NodeArray2& r, const std::vector<bool>& wall,
                               const std::vector<bool>& frozen, const EllipticControls& c,
                               const SpacingError& spacing_error) {
  if (r.ni < 2 || r.nj < 2 || c.iterations <= 0) return {};
  Smoother s(r, wall, frozen, c);
  return s.run(spacing_error);
}

}  // namespace sg::gridgen
