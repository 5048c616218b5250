#include "structure/plate.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/error.hpp"
#include "gridgen/naca.hpp"

namespace sg::structure {

PlateMaterial isotropic_material(double E, double nu, double rho) {
  const double G = E / (2 * (1 + nu));
  return {E, E, G, nu, G, G, rho, 0.0, 5.0 / 6.0};
}

PlateMaterial agard445_weakened_material() {
  PlateMaterial m{3.151e9, 0.4162e9, 0.4392e9, 0.31, 0.4392e9, 0.4392e9, 381.98, 0.0, 5.0 / 6.0};
  m.grain_angle = std::numbers::pi / 2 - agard445_planform().sweep(0.25);  // from x: 45°
  return m;
}

Eigen::Matrix3d plane_stress_stiffness(const PlateMaterial& m) {
  const double nu21 = m.nu12 * m.E2 / m.E1;
  const double den = 1 - m.nu12 * nu21;
  const double Q11 = m.E1 / den, Q22 = m.E2 / den, Q12 = m.nu12 * m.E2 / den, Q66 = m.G12;
  const double c = std::cos(m.grain_angle), s = std::sin(m.grain_angle);
  const double c2 = c * c, s2 = s * s, c4 = c2 * c2, s4 = s2 * s2;
  Eigen::Matrix3d Q;
  Q(0, 0) = Q11 * c4 + 2 * (Q12 + 2 * Q66) * s2 * c2 + Q22 * s4;
  Q(1, 1) = Q11 * s4 + 2 * (Q12 + 2 * Q66) * s2 * c2 + Q22 * c4;
  Q(0, 1) = (Q11 + Q22 - 4 * Q66) * s2 * c2 + Q12 * (s4 + c4);
  Q(0, 2) = (Q11 - Q12 - 2 * Q66) * s * c2 * c + (Q12 - Q22 + 2 * Q66) * s2 * s * c;
  Q(1, 2) = (Q11 - Q12 - 2 * Q66) * s2 * s * c + (Q12 - Q22 + 2 * Q66) * s * c2 * c;
  Q(2, 2) = (Q11 + Q22 - 2 * Q12 - 2 * Q66) * s2 * c2 + Q66 * (s4 + c4);
  Q(1, 0) = Q(0, 1), Q(2, 0) = Q(0, 2), Q(2, 1) = Q(1, 2);
  return Q;
}

Eigen::Matrix2d transverse_shear_moduli(const PlateMaterial& m) {
  const double c = std::cos(m.grain_angle), s = std::sin(m.grain_angle);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R * Eigen::Vector2d(m.G13, m.G23).asDiagonal() * R.transpose();
}

QuadMesh rectangle_mesh(double a, double b, int nx, int ny) {
  if (nx < 1 || ny < 1) input_error("rectangle_mesh: needs at least 1 x 1 elements");
  QuadMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.xy.push_back({a * i / nx, b * j / ny});
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n0 = j * (nx + 1) + i;
      m.quads.push_back({n0, n0 + 1, n0 + nx + 2, n0 + nx + 1});
    }
  return m;
}

QuadMesh rotated(const QuadMesh& mesh, double angle) {
  QuadMesh m = mesh;
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto& p : m.xy) p = {c * p[0] - s * p[1], s * p[0] + c * p[1]};
  return m;
}

double Trapezoid::sweep(double s) const {
  // Line of chord fraction s: from (s c_r, 0) to (x_tip + s c_t, b).
  return std::atan2(tip_le_x + s * tip_chord - s * root_chord, semispan);
}

Trapezoid agard445_planform() {
  return {0.557784, 0.368194, 0.762, 0.809396};
}

QuadMesh trapezoid_mesh(const Trapezoid& p, int n_chord, int n_span) {
  if (n_chord < 1 || n_span < 1) input_error("trapezoid_mesh: needs at least 1 x 1 elements");
  QuadMesh m = rectangle_mesh(1, 1, n_chord, n_span);
  for (auto& q : m.xy) {
    const double y = q[1] * p.semispan;
    q = {p.le_x(y) + q[0] * p.chord(y), y};
  }
  return m;
}

namespace {

constexpr double kXiA[4] = {-1, 1, 1, -1}, kEtaA[4] = {-1, -1, 1, 1};

// Bilinear shape functions N_a = ¼(1 + ξ_a ξ)(1 + η_a η) and their parametric derivatives.
struct Shape {
  double N[4], dxi[4], deta[4];
};
Shape shape(double xi, double eta) {
  Shape s;
  for (int a = 0; a < 4; ++a) {
    s.N[a] = 0.25 * (1 + kXiA[a] * xi) * (1 + kEtaA[a] * eta);
    s.dxi[a] = 0.25 * kXiA[a] * (1 + kEtaA[a] * eta);
    s.deta[a] = 0.25 * kEtaA[a] * (1 + kXiA[a] * xi);
  }
  return s;
}

using Xy4 = std::array<std::array<double, 2>, 4>;
using Row12 = Eigen::Matrix<double, 1, 12>;

// Jacobian J = [x_ξ y_ξ; x_η y_η] at (ξ, η).
Eigen::Matrix2d jacobian(const Xy4& xy, const Shape& s) {
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  for (int a = 0; a < 4; ++a) {
    J(0, 0) += s.dxi[a] * xy[a][0], J(0, 1) += s.dxi[a] * xy[a][1];
    J(1, 0) += s.deta[a] * xy[a][0], J(1, 1) += s.deta[a] * xy[a][1];
  }
  return J;
}

// Covariant transverse shear strain γ_r = w,r + βx x,r + βy y,r (r = ξ for dir 0, η for dir 1)
// as a row on the element DOFs, evaluated with the displacement interpolation at (ξ, η).
Row12 covariant_shear(const Xy4& xy, double xi, double eta, int dir) {
  const Shape s = shape(xi, eta);
  const double* dN = dir == 0 ? s.dxi : s.deta;
  double xr = 0, yr = 0;
  for (int a = 0; a < 4; ++a) xr += dN[a] * xy[a][0], yr += dN[a] * xy[a][1];
  Row12 row;
  for (int a = 0; a < 4; ++a) {
    row(3 * a + kW) = dN[a];
    row(3 * a + kBetaX) = s.N[a] * xr;
    row(3 * a + kBetaY) = s.N[a] * yr;
  }
  return row;
}

}  // namespace

void mitc4_element(const Xy4& xy, const Thickness& thickness, const PlateMaterial& mat, Mat12& K,
                   Mat12& M) {
  const Eigen::Matrix3d Q = plane_stress_stiffness(mat);
  const Eigen::Matrix2d G = transverse_shear_moduli(mat);
  // Tying rows: γ_ξ at B = (0, −1), D = (0, 1); γ_η at A = (−1, 0), C = (1, 0).
  const Row12 gB = covariant_shear(xy, 0, -1, 0), gD = covariant_shear(xy, 0, 1, 0);
  const Row12 gA = covariant_shear(xy, -1, 0, 1), gC = covariant_shear(xy, 1, 0, 1);
  const double gp[3] = {-std::sqrt(0.6), 0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  K.setZero(), M.setZero();
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) {
      const double xi = gp[p], eta = gp[q];
      const Shape s = shape(xi, eta);
      const Eigen::Matrix2d J = jacobian(xy, s);
      const double detJ = J.determinant();
      SG_ASSERT(detJ > 0);  // counter-clockwise, non-degenerate element
      const Eigen::Matrix2d Ji = J.inverse();
      double x = 0, y = 0;
      for (int a = 0; a < 4; ++a) x += s.N[a] * xy[a][0], y += s.N[a] * xy[a][1];
      const double t = thickness(x, y);
      const double dA = detJ * gw[p] * gw[q];
      // Bending: κ = (βx,x, βy,y, βx,y + βy,x), (N,x, N,y) = J⁻¹ (N,ξ, N,η).
      Eigen::Matrix<double, 3, 12> Bb = Eigen::Matrix<double, 3, 12>::Zero();
      Eigen::Matrix<double, 2, 12> Bs;
      for (int a = 0; a < 4; ++a) {
        const double Nx = Ji(0, 0) * s.dxi[a] + Ji(0, 1) * s.deta[a];
        const double Ny = Ji(1, 0) * s.dxi[a] + Ji(1, 1) * s.deta[a];
        Bb(0, 3 * a + kBetaX) = Nx;
        Bb(1, 3 * a + kBetaY) = Ny;
        Bb(2, 3 * a + kBetaX) = Ny, Bb(2, 3 * a + kBetaY) = Nx;
      }
      // Assumed shear: covariant strains from the tying points, then (γxz, γyz) = J⁻¹ (γ_ξ, γ_η).
      Bs.row(0) = 0.5 * (1 - eta) * gB + 0.5 * (1 + eta) * gD;
      Bs.row(1) = 0.5 * (1 - xi) * gA + 0.5 * (1 + xi) * gC;
      Bs = (Ji * Bs).eval();
      K += (Bb.transpose() * (t * t * t / 12 * Q) * Bb +
            Bs.transpose() * (mat.shear_factor * t * G) * Bs) *
           dA;
      const double mw = mat.rho * t * dA, mr = mat.rho * t * t * t / 12 * dA;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const double nn = s.N[a] * s.N[b];
          M(3 * a + kW, 3 * b + kW) += mw * nn;
          M(3 * a + kBetaX, 3 * b + kBetaX) += mr * nn;
          M(3 * a + kBetaY, 3 * b + kBetaY) += mr * nn;
        }
    }
}

PlateModes plate_modes(const PlateProblem& pb, int n_modes) {
  using Sparse = Eigen::SparseMatrix<double>;
  const int nn = int(pb.mesh.xy.size()), ndof = 3 * nn;
  // Free-DOF numbering.
  std::vector<int> map(ndof, 0);
  for (int d : pb.fixed_dofs) {
    if (d < 0 || d >= ndof) input_error("plate: fixed DOF {} outside 0..{}", d, ndof - 1);
    map[d] = -1;
  }
  int nf = 0;
  for (int& m : map) m = (m < 0) ? -1 : nf++;
  if (n_modes < 1 || n_modes > nf)
    input_error("plate: asked for {} modes of a model with {} free DOFs", n_modes, nf);

  // Assembly of K and M on the free DOFs; the plate mass ∫ρt dA from the w-block row sums.
  std::vector<Eigen::Triplet<double>> tk, tm;
  double mass = 0;
  for (const auto& quad : pb.mesh.quads) {
    Xy4 xy;
    for (int a = 0; a < 4; ++a) xy[a] = pb.mesh.xy[quad[a]];
    Mat12 Ke, Me;
    mitc4_element(xy, pb.thickness, pb.material, Ke, Me);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) mass += Me(3 * a + kW, 3 * b + kW);
    for (int i = 0; i < 12; ++i) {
      const int gi = map[3 * quad[i / 3] + i % 3];
      if (gi < 0) continue;
      for (int j = 0; j < 12; ++j) {
        const int gj = map[3 * quad[j / 3] + j % 3];
        if (gj < 0) continue;
        tk.emplace_back(gi, gj, Ke(i, j));
        if (Me(i, j) != 0) tm.emplace_back(gi, gj, Me(i, j));
      }
    }
  }
  Sparse K(nf, nf), M(nf, nf);
  K.setFromTriplets(tk.begin(), tk.end());
  M.setFromTriplets(tm.begin(), tm.end());

  // Subspace iteration (Bathe, Finite Element Procedures §11.6): X ← K⁻¹ M X, Rayleigh–Ritz on
  // span X (Kr = Yᵀ K Y = Yᵀ M X, Mr = Yᵀ M Y), q = max(2p, p + 8) vectors; converges like
  // (λ_p/λ_{q+1})^k. Stops when the first p eigenvalues change by less than 1e-12 (relative).
  Eigen::SimplicialLDLT<Sparse> ldlt(K);
  if (ldlt.info() != Eigen::Success)
    input_error("plate: stiffness matrix is singular (is the plate constrained?)");
  const int p = n_modes, q = std::min(nf, std::max(2 * p, p + 8));
  Eigen::MatrixXd X(nf, q);
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;  // fixed seed: reproducible start vectors
  for (int j = 0; j < q; ++j)
    for (int i = 0; i < nf; ++i) {
      seed = seed * 6364136223846793005ull + 1442695040888963407ull;
      X(i, j) = double(seed >> 11) / double(1ull << 53) - 0.5;
    }
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(q);
  bool converged = false;
  for (int it = 0; it < 500 && !converged; ++it) {
    const Eigen::MatrixXd MX = M * X;
    const Eigen::MatrixXd Y = ldlt.solve(MX);
    Eigen::MatrixXd Kr = Y.transpose() * MX, Mr = Y.transpose() * (M * Y);
    Kr = 0.5 * (Kr + Kr.transpose()).eval(), Mr = 0.5 * (Mr + Mr.transpose()).eval();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(Kr, Mr);
    X = Y * ges.eigenvectors();  // M-orthonormal
    const Eigen::VectorXd l = ges.eigenvalues();
    converged = it > 0 &&
                ((l.head(p) - lambda.head(p)).array().abs() / l.head(p).array()).maxCoeff() < 1e-12;
    lambda = l;
  }
  if (!converged) input_error("plate: subspace iteration did not converge in 500 iterations");
  if (!(lambda(0) > 0)) input_error("plate: non-positive eigenvalue (is the plate constrained?)");

  PlateModes out;
  out.mass = mass;
  out.n_free_dofs = nf;
  out.shapes = Eigen::MatrixXd::Zero(ndof, p);
  for (int k = 0; k < p; ++k) {
    out.freq_hz.push_back(std::sqrt(lambda(k)) / (2 * std::numbers::pi));
    for (int d = 0; d < ndof; ++d)
      if (map[d] >= 0) out.shapes(d, k) = X(map[d], k);
    // Sign: the largest |w| positive.
    int imax = 0;
    for (int i = 0; i < nn; ++i)
      if (std::abs(out.shapes(3 * i, k)) > std::abs(out.shapes(3 * imax, k))) imax = i;
    if (out.shapes(3 * imax, k) < 0) out.shapes.col(k) *= -1;
  }
  return out;
}

std::vector<double> plate_deflection(const QuadMesh& mesh, const Eigen::VectorXd& dofs,
                                     const std::vector<Vec3>& points) {
  SG_ASSERT(dofs.size() == 3 * Eigen::Index(mesh.xy.size()));
  std::vector<double> w(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d X(points[k].x, points[k].y);
    double best = 1e300;
    for (const auto& quad : mesh.quads) {
      Xy4 xy;
      for (int a = 0; a < 4; ++a) xy[a] = mesh.xy[quad[a]];
      // Inverse bilinear map by Newton from the element centre.
      Eigen::Vector2d r(0, 0);
      for (int it = 0; it < 20; ++it) {
        const Shape s = shape(r(0), r(1));
        Eigen::Vector2d x(0, 0);
        for (int a = 0; a < 4; ++a) x += s.N[a] * Eigen::Vector2d(xy[a][0], xy[a][1]);
        const Eigen::Matrix2d J = jacobian(xy, s);
        const Eigen::Vector2d dr = J.transpose().lu().solve(X - x);
        r += dr;
        if (dr.norm() < 1e-14) break;
      }
      const double outside = std::max(std::abs(r(0)), std::abs(r(1))) - 1;
      if (!std::isfinite(outside) || outside >= best) continue;
      best = outside;
      const Shape s = shape(std::clamp(r(0), -1.0, 1.0), std::clamp(r(1), -1.0, 1.0));
      w[k] = 0;
      for (int a = 0; a < 4; ++a) w[k] += s.N[a] * dofs(3 * quad[a] + kW);
      if (outside <= 0) break;
    }
    if (best > 1e-2)
      input_error("plate: point ({}, {}) lies outside the plate mesh", points[k].x, points[k].y);
  }
  return w;
}

Thickness wing_thickness(const Trapezoid& planform, const std::string& airfoil) {
  const gridgen::NacaSection section = gridgen::parse_naca(airfoil, true);
  return [planform, section](double x, double y) {
    const double c = planform.chord(y);
    return 2 * section.half_thickness((x - planform.le_x(y)) / c) * c;
  };
}

PlateProblem agard445_plate_problem(const Agard445PlateSpec& spec) {
  PlateProblem pb;
  pb.mesh = trapezoid_mesh(spec.planform, spec.n_chord, spec.n_span);
  pb.thickness = wing_thickness(spec.planform, spec.airfoil);
  pb.material = spec.material;
  // Root (j = 0) nodes with chord fraction in [clamp_from, clamp_to]: w, βx, βy fixed.
  for (int i = 0; i <= spec.n_chord; ++i) {
    const double s = double(i) / spec.n_chord;
    if (s < spec.clamp_from - 1e-9 || s > spec.clamp_to + 1e-9) continue;
    for (PlateDof d : {kW, kBetaX, kBetaY}) pb.fixed_dofs.push_back(plate_dof(i, d));
  }
  if (pb.fixed_dofs.empty())
    input_error("agard445 plate: no root node within the clamp range [{}, {}]", spec.clamp_from,
                spec.clamp_to);
  return pb;
}

ModalModel agard445_modal_model(const Agard445PlateSpec& spec, const std::vector<Vec3>& nodes,
                                PlateModes* modes_out) {
  const PlateProblem pb = agard445_plate_problem(spec);
  PlateModes modes = plate_modes(pb, spec.n_modes);
  ModalModel model;
  model.nodes = nodes;
  for (int k = 0; k < spec.n_modes; ++k) {
    const std::vector<double> w = plate_deflection(pb.mesh, modes.shapes.col(k), nodes);
    Mode m;
    m.name = fmt::format("plate mode {}", k + 1);
    m.freq_hz = modes.freq_hz[k];
    m.gen_mass = 1;
    m.damping = 0;
    for (double wi : w) m.shape.push_back({0, 0, wi});
    model.modes.push_back(std::move(m));
  }
  if (modes_out) *modes_out = std::move(modes);
  return model;
}

double mac(const std::vector<double>& a, const std::vector<double>& b) {
  SG_ASSERT(a.size() == b.size());
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    ab += a[i] * b[i], aa += a[i] * a[i], bb += b[i] * b[i];
  return aa > 0 && bb > 0 ? ab * ab / (aa * bb) : 0.0;
}

}  // namespace sg::structure
