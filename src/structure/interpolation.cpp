#include "structure/interpolation.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace sg::structure {

Eigen::MatrixXd tps_transfer_matrix(const std::vector<Vec3>& sources,
                                    const std::vector<Vec3>& targets, const TpsOptions& opt) {
  const int a = opt.plane_axes[0], b = opt.plane_axes[1];
  if (a < 0 || a > 2 || b < 0 || b > 2 || a == b)
    input_error("thin-plate spline: plane_axes must be two different axes of 0..2, got {{{},{}}}",
                a, b);
  if (!(opt.regularisation >= 0))
    input_error("thin-plate spline: regularisation must be >= 0, got {}", opt.regularisation);
  const int ns = int(sources.size()), nt = int(targets.size());
  if (ns < 3) input_error("thin-plate spline: needs at least 3 source points, got {}", ns);

  // Centre and scale: x̂ = (x − x̄)/L with L the largest in-plane extent of the sources.
  double cx = 0, cy = 0;
  for (const Vec3& p : sources) cx += p[a], cy += p[b];
  cx /= ns, cy /= ns;
  double L = 0;
  for (const Vec3& p : sources) L = std::max({L, std::abs(p[a] - cx), std::abs(p[b] - cy)});
  if (!(L > 0)) input_error("thin-plate spline: all {} source points coincide", ns);
  auto plane = [&](const Vec3& p) { return Eigen::Vector2d((p[a] - cx) / L, (p[b] - cy) / L); };

  // Saddle-point system A = [Φ + λI, P; Pᵀ, 0] of size ns + 3.
  const int n = ns + 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  std::vector<Eigen::Vector2d> xs(ns);
  for (int j = 0; j < ns; ++j) xs[j] = plane(sources[j]);
  for (int i = 0; i < ns; ++i) {
    for (int j = 0; j < ns; ++j) {
      const double r = (xs[i] - xs[j]).norm();
      // Two sources at one place make A singular: without smoothing the spline would split their
      // weight arbitrarily, and differing displacements there (the two skins of a wing box) would
      // give an arbitrary blend of the two.
      if (j > i && r <= 1e-10 && opt.regularisation == 0)
        input_error(
            "thin-plate spline: source points {} and {} (counted from 1) lie at the same place "
            "in the plane of axes {},{} ({}, {}); the spline needs one point per place (keep one, "
            "e.g. the mid-surface node of a two-skin model)",
            i + 1, j + 1, a, b, sources[i][a], sources[i][b]);
      A(i, j) = tps_kernel(r);
    }
    A(i, i) += opt.regularisation;
    A(i, ns) = A(ns, i) = 1;
    A(i, ns + 1) = A(ns + 1, i) = xs[i].x();
    A(i, ns + 2) = A(ns + 2, i) = xs[i].y();
  }
  // Collinear sources leave P rank-deficient: the linear part is not determined.
  Eigen::MatrixXd P(ns, 3);
  for (int j = 0; j < ns; ++j) P.row(j) << 1, xs[j].x(), xs[j].y();
  if (Eigen::FullPivLU<Eigen::MatrixXd>(P).rank() < 3)
    input_error("thin-plate spline: the {} source points are collinear in the plane of axes {},{}",
                ns, a, b);

  // Target evaluation rows B = [φ(|x_t − x_j|), 1, x_t, y_t]; H = (B A⁻¹)[:, 0:ns]. A is
  // symmetric, so H = ((A⁻¹ Bᵀ)ᵀ) restricted to the source columns.
  Eigen::MatrixXd Bt(n, nt);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector2d xt = plane(targets[t]);
    for (int j = 0; j < ns; ++j) Bt(j, t) = tps_kernel((xt - xs[j]).norm());
    Bt(ns, t) = 1, Bt(ns + 1, t) = xt.x(), Bt(ns + 2, t) = xt.y();
  }
  const Eigen::MatrixXd X = A.fullPivLu().solve(Bt);
  return X.topRows(ns).transpose();
}

std::vector<Vec3> transfer(const Eigen::MatrixXd& H, const std::vector<Vec3>& u_s) {
  SG_ASSERT(H.cols() == Eigen::Index(u_s.size()));
  std::vector<Vec3> u_t(H.rows());
  for (Eigen::Index t = 0; t < H.rows(); ++t)
    for (Eigen::Index s = 0; s < H.cols(); ++s) u_t[t] += H(t, s) * u_s[s];
  return u_t;
}

std::vector<Vec3> transfer_transpose(const Eigen::MatrixXd& H, const std::vector<Vec3>& F_t) {
  SG_ASSERT(H.rows() == Eigen::Index(F_t.size()));
  std::vector<Vec3> F_s(H.cols());
  for (Eigen::Index t = 0; t < H.rows(); ++t)
    for (Eigen::Index s = 0; s < H.cols(); ++s) F_s[s] += H(t, s) * F_t[t];
  return F_s;
}

ModalModel interpolate_modes(const ModalModel& model, const std::vector<Vec3>& targets,
                             const TpsOptions& opt) {
  check_modal(model, "interpolate_modes");
  const Eigen::MatrixXd H = tps_transfer_matrix(model.nodes, targets, opt);
  ModalModel out;
  out.nodes = targets;
  for (const Mode& m : model.modes) {
    Mode mt = m;
    mt.shape = transfer(H, m.shape);
    out.modes.push_back(std::move(mt));
  }
  return out;
}

}  // namespace sg::structure
