#include "structure/rom.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace sg::structure {

using cd = std::complex<double>;

ModalState GaussianPulse::at(double t, int n_modes) const {
  ModalState s;
  s.xi.assign(n_modes, 0.0);
  s.xi_dot.assign(n_modes, 0.0);
  auto xi = [&](double tt) {
    const double x = (tt - t0) / sigma;
    return amplitude * std::exp(-0.5 * x * x);
  };
  s.xi[mode] = xi(t);
  s.xi_dot[mode] = dt > 0 ? (3 * xi(t) - 4 * xi(t - dt) + xi(t - 2 * dt)) / (2 * dt)
                          : -xi(t) * (t - t0) / (sigma * sigma);
  return s;
}

namespace {

// ∫ x(t) e^{−iωt} dt over the samples t_n = (n + 1) dt (trapezoidal: the records start and end
// at rest, so the plain sum).
cd fourier(const std::vector<double>& x, double dt, double omega, double base = 0) {
  cd sum = 0;
  for (std::size_t n = 0; n < x.size(); ++n)
    sum += (x[n] - base) * std::exp(cd(0, -omega * dt * double(n + 1)));
  return sum * dt;
}

}  // namespace

GafSamples gaf_from_pulses(const std::vector<PulseRun>& runs, double b, double speed, double qinf,
                           double k_max, int n_k) {
  const int n = int(runs.size());
  if (n == 0) input_error("reduced-order model: no pulse runs");
  std::vector<const PulseRun*> by_mode(n, nullptr);
  for (const auto& r : runs) {
    if (r.mode < 0 || r.mode >= n || by_mode[r.mode])
      input_error(
          "reduced-order model: expected one pulse run per mode 1..{}, got mode {} "
          "again or out of range",
          n, r.mode + 1);
    if (int(r.q.size()) != n || r.xi.size() < 8 || r.dt <= 0 || r.dt != runs[0].dt)
      input_error(
          "reduced-order model: the run of mode {} has {} forces, {} samples and "
          "dt = {}; expected {} forces, at least 8 samples and the same dt in every run",
          r.mode + 1, r.q.size(), r.xi.size(), r.dt, n);
    for (const auto& q : r.q)
      if (q.size() != r.xi.size())
        input_error("reduced-order model: the run of mode {} has records of unequal length",
                    r.mode + 1);
    by_mode[r.mode] = &r;
  }
  const double dt = runs[0].dt;
  // The highest ω where every pulse still has 10⁻³ of its peak spectrum, below Nyquist.
  double w_max = std::numbers::pi / dt;
  for (const PulseRun* r : by_mode) {
    const double peak = std::abs(fourier(r->xi, dt, 0));
    if (!(peak > 0)) input_error("reduced-order model: the pulse of mode {} is zero", r->mode + 1);
    const int scan = 400;
    for (int i = 1; i <= scan; ++i) {
      const double w = w_max * i / scan;
      if (std::abs(fourier(r->xi, dt, w)) < 1e-3 * peak) {
        w_max = w_max * (i - 1) / scan;
        break;
      }
    }
  }
  if (w_max <= 0) input_error("reduced-order model: the pulses have no usable spectrum");
  if (k_max > 0) w_max = std::min(w_max, k_max * speed / b);
  GafSamples s;
  for (int m = 0; m < n_k; ++m) {
    // Denser at low k, where the circulatory lag shapes the forces.
    const double f = double(m) / (n_k - 1);
    const double w = w_max * f * f;
    CMatrix q(n, n);
    for (int j = 0; j < n; ++j) {
      const PulseRun& r = *by_mode[j];
      const cd xj = fourier(r.xi, dt, w);
      for (int i = 0; i < n; ++i) q(i, j) = fourier(r.q[i], dt, w, r.q[i][0]) / (xj * qinf);
    }
    s.k.push_back(w * b / speed);
    s.q.push_back(q);
  }
  return s;
}

CMatrix Rfa::eval(cd p) const {
  const Eigen::Index n = a[0].rows();
  CMatrix q = a[0].cast<cd>() + p * a[1].cast<cd>() + p * p * a[2].cast<cd>();
  for (std::size_t l = 0; l < beta.size(); ++l) q += (p / (p + beta[l])) * a[3 + l].cast<cd>();
  (void)n;
  return q;
}

Rfa fit_rfa(const GafSamples& s, std::vector<double> beta, int n_lags, double k_c) {
  if (s.k.size() < 4)
    input_error("reduced-order model: too few frequencies to fit ({})", s.k.size());
  const double k_max = *std::max_element(s.k.begin(), s.k.end());
  if (beta.empty())  // log-spaced from k_max/80 to k_max/2
    for (int l = 0; l < n_lags; ++l)
      beta.push_back(k_max / 2 *
                     std::pow(1.0 / 40, double(n_lags - 1 - l) / std::max(1, n_lags - 1)));
  const int L = int(beta.size()), nc = 3 + L, nk = int(s.k.size());
  const Eigen::Index n = s.q[0].rows();
  // Rows: Re and Im at each k; columns: the coefficients of A0, A1, A2, A_{l+2}.
  if (k_c < 0) k_c = k_max / 8;
  Eigen::VectorXd w(2 * nk);
  Eigen::MatrixXd basis(2 * nk, nc);
  for (int m = 0; m < nk; ++m) {
    const cd p(0, s.k[m]);
    std::vector<cd> f = {1.0, p, p * p};
    for (double b : beta) f.push_back(p / (p + b));
    for (int c = 0; c < nc; ++c) {
      basis(2 * m, c) = f[c].real();
      basis(2 * m + 1, c) = f[c].imag();
    }
    w(2 * m) = w(2 * m + 1) = k_c > 0 ? 1 / (1 + std::pow(s.k[m] / k_c, 2)) : 1.0;
  }
  const auto qr = (w.asDiagonal() * basis).colPivHouseholderQr();
  Rfa r;
  r.beta = beta;
  r.a.assign(nc, Eigen::MatrixXd::Zero(n, n));
  double err = 0, top = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      Eigen::VectorXd rhs(2 * nk);
      for (int m = 0; m < nk; ++m) {
        rhs(2 * m) = s.q[m](i, j).real();
        rhs(2 * m + 1) = s.q[m](i, j).imag();
        top = std::max(top, std::abs(s.q[m](i, j)));
      }
      const Eigen::VectorXd c = qr.solve(w.asDiagonal() * rhs);
      for (int k = 0; k < nc; ++k) r.a[k](i, j) = c(k);
      err += (basis * c - rhs).squaredNorm();
    }
  r.rms_error = top > 0 ? std::sqrt(err / (nk * n * n)) / top : 0;
  return r;
}

Eigen::MatrixXd AeroelasticRom::system(double u) const {
  const int n = int(modes.size()), L = int(rfa.beta.size()), N = n * (2 + L);
  const double q = 0.5 * rho * u * u, tb = b / u;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n), C = M, K = M;
  for (int i = 0; i < n; ++i) {
    M(i, i) = modes[i].mass;
    C(i, i) = 2 * modes[i].mass * modes[i].zeta * modes[i].omega;
    K(i, i) = modes[i].mass * modes[i].omega * modes[i].omega;
  }
  const Eigen::MatrixXd Mbar = M - q * tb * tb * rfa.a[2];
  const auto inv = Mbar.partialPivLu();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  A.block(0, n, n, n).setIdentity();
  A.block(n, 0, n, n) = inv.solve(-(K - q * rfa.a[0]));
  A.block(n, n, n, n) = inv.solve(-(C - q * tb * rfa.a[1]));
  for (int l = 0; l < L; ++l) {
    A.block(n, (2 + l) * n, n, n) = inv.solve(q * rfa.a[3 + l]);
    A.block((2 + l) * n, n, n, n).setIdentity();
    A.block((2 + l) * n, (2 + l) * n, n, n) = -rfa.beta[l] / tb * Eigen::MatrixXd::Identity(n, n);
  }
  return A;
}

CMatrix AeroelasticRom::dynamic_matrix(cd s, double u) const {
  const int n = int(modes.size());
  const cd d = dt > 0 ? (3.0 - 4.0 * std::exp(-s * dt) + std::exp(-2.0 * s * dt)) / (2 * dt) : s;
  CMatrix t = -0.5 * rho * u * u * rfa.eval(s * b / u);
  for (int i = 0; i < n; ++i) {
    const ModeParams& m = modes[i];
    t(i, i) += m.mass * (d * d + 2 * m.zeta * m.omega * d + m.omega * m.omega);
  }
  return t;
}

std::vector<RomRoot> AeroelasticRom::roots(double u) const {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(system(u), false);
  std::vector<RomRoot> out;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    cd s = es.eigenvalues()(i);
    if (s.imag() <= 1e-9 * std::abs(s)) continue;
    if (dt > 0) {  // Newton on det T(s) from the continuous root
      bool converged = false;
      for (int it = 0; it < 40 && !converged; ++it) {
        const cd h = 1e-7 * std::abs(s);
        const cd f = dynamic_matrix(s, u).determinant();
        const cd df = (dynamic_matrix(s + h, u).determinant() - f) / h;
        if (!(std::abs(df) > 0)) break;
        const cd step = f / df;
        s -= step;
        converged = std::abs(step) < 1e-11 * std::abs(s);
      }
      if (!converged || s.imag() <= 1e-9 * std::abs(s)) continue;
    }
    out.push_back({s, -s.real() / std::abs(s), std::abs(s)});
  }
  std::sort(out.begin(), out.end(),
            [](const RomRoot& a, const RomRoot& b) { return a.omega < b.omega; });
  return out;
}

RomFlutter rom_flutter(const AeroelasticRom& m, double u_lo, double u_hi, int n_scan,
                       double rel_tol) {
  // The least damping over the oscillatory roots, and where it is.
  auto least = [&](double u) {
    const auto r = m.roots(u);
    std::size_t k = 0;
    for (std::size_t i = 1; i < r.size(); ++i)
      if (r[i].zeta < r[k].zeta) k = i;
    return std::pair{r.empty() ? 1.0 : r[k].zeta, r.empty() ? RomRoot{} : r[k]};
  };
  RomFlutter f;
  double u0 = u_lo, z0 = least(u_lo).first;
  for (int i = 1; i <= n_scan; ++i) {
    const double u1 = u_lo + (u_hi - u_lo) * i / n_scan;
    const double z1 = least(u1).first;
    if ((z0 > 0) != (z1 > 0)) {
      double a = u0, b = u1, za = z0;
      while (b - a > rel_tol * b) {
        const double c = 0.5 * (a + b), zc = least(c).first;
        if ((zc > 0) == (za > 0)) {
          a = c;
          za = zc;
        } else {
          b = c;
        }
      }
      const double u = 0.5 * (a + b);
      if (!f.speed && z0 > 0) {
        f.speed = u;
        const auto [z, root] = least(u);
        f.omega = root.omega;
        const auto all = m.roots(u);
        for (std::size_t k = 0; k < all.size(); ++k)
          if (all[k].s == root.s) f.branch = int(k);
      } else {
        f.other_speeds.push_back(u);
      }
    }
    u0 = u1;
    z0 = z1;
  }
  if (!f.speed)
    f.note = z0 > 0 ? fmt::format("stable over the whole range up to U = {:.4g} m/s", u_hi)
                    : fmt::format("unstable already at U = {:.4g} m/s", u_lo);
  return f;
}

}  // namespace sg::structure
