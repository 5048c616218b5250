#include "structure/identify.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.hpp"

namespace sg::structure {

PoleFit matrix_pencil(const std::vector<double>& x, double dt, int n_poles,
                      double pencil_fraction) {
  using cplx = std::complex<double>;
  const int N = int(x.size()), M = n_poles;
  if (!(dt > 0)) input_error("identify: time step must be positive, got {}", dt);
  if (M < 1) input_error("identify: needs at least one pole");
  if (N < 4 * M)
    input_error("identify: {} samples are too few for {} poles (need at least {})", N, M, 4 * M);
  for (int k = 0; k < N; ++k)
    if (!std::isfinite(x[k])) input_error("identify: sample {} is not finite", k);
  // Pencil parameter M ≤ L ≤ N − M.
  const int L = std::clamp(int(pencil_fraction * N), M, N - M);

  // Hankel matrix Y(i, j) = x_{i+j}, (N − L) × (L + 1); its row space is spanned by
  // (1, z_m, …, z_m^L). With V the M dominant right singular vectors, V₁ = V[0:L], V₂ = V[1:L+1]
  // satisfy V₂ = V₁ T⁻¹ Λ T, so the poles are the eigenvalues of V₁⁺ V₂ (noise filtered by the
  // rank-M truncation).
  Eigen::MatrixXd Y(N - L, L + 1);
  for (int i = 0; i < N - L; ++i)
    for (int j = 0; j <= L; ++j) Y(i, j) = x[i + j];
  Eigen::BDCSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeThinV);
  const Eigen::MatrixXd V = svd.matrixV().leftCols(M);
  const Eigen::MatrixXd V1 = V.topRows(L), V2 = V.bottomRows(L);
  const Eigen::MatrixXd Z = V1.completeOrthogonalDecomposition().solve(V2);
  const Eigen::VectorXcd z = Eigen::EigenSolver<Eigen::MatrixXd>(Z, false).eigenvalues();

  // Residues c_m: least squares on the Vandermonde system x_k = Σ c_m z_m^k.
  Eigen::MatrixXcd A(N, M);
  for (int m = 0; m < M; ++m) {
    cplx p = 1;
    for (int k = 0; k < N; ++k) A(k, m) = p, p *= z(m);
  }
  Eigen::VectorXcd b(N);
  for (int k = 0; k < N; ++k) b(k) = x[k];
  const Eigen::VectorXcd c = A.colPivHouseholderQr().solve(b);

  PoleFit fit;
  for (int m = 0; m < M; ++m) {
    const cplx s = std::log(z(m)) / dt;  // s = ln z / Δt (principal branch: |ω_d Δt| < π)
    fit.re.push_back(s.real()), fit.im.push_back(s.imag());
    fit.amp_re.push_back(c(m).real()), fit.amp_im.push_back(c(m).imag());
  }
  return fit;
}

std::vector<IdentifiedMode> identify_modes(const std::vector<double>& x, double dt,
                                           const IdentifyOptions& opt) {
  if (opt.n_modes < 1) input_error("identify: n_modes must be >= 1, got {}", opt.n_modes);
  const int M = 2 * opt.n_modes + (opt.fit_mean ? 1 : 0);
  const PoleFit fit = matrix_pencil(x, dt, M, opt.pencil_fraction);
  std::vector<IdentifiedMode> modes;
  for (std::size_t m = 0; m < fit.re.size(); ++m) {
    if (!(fit.im[m] > 0)) continue;  // one of each conjugate pair; real poles are offsets
    const double sabs = std::hypot(fit.re[m], fit.im[m]);
    IdentifiedMode id;
    id.freq_hz = sabs / (2 * std::numbers::pi);
    id.damped_freq_hz = fit.im[m] / (2 * std::numbers::pi);
    id.zeta = -fit.re[m] / sabs;
    id.amplitude = 2 * std::hypot(fit.amp_re[m], fit.amp_im[m]);
    id.phase = std::atan2(fit.amp_im[m], fit.amp_re[m]);
    modes.push_back(id);
  }
  std::sort(modes.begin(), modes.end(), [](const IdentifiedMode& a, const IdentifiedMode& b) {
    return a.amplitude > b.amplitude;
  });
  return modes;
}

IdentifiedMode identify_dominant(const std::vector<double>& x, double dt) {
  const auto modes = identify_modes(x, dt, {});
  if (modes.empty())
    input_error("identify: the record shows no oscillation (no complex pole pair found)");
  return modes.front();
}

}  // namespace sg::structure
