// Built-in orthotropic plate model of a thin wing (docs/structure.md §5): MITC4 Mindlin–Reissner
// quadrilaterals (Bathe & Dvorkin 1985) with a thickness field t(x, y), consistent translational
// and rotary mass, clamped degrees of freedom, and the first modes by a generalised symmetric
// eigen-solve (subspace iteration on a sparse LDLᵀ of K). The AGARD 445.6 weakened wing is one
// instance (agard445_*): 65A004 streamwise sections on the trapezoidal planform, clamped over the
// middle of the root chord as in the reference structural model.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "structure/modal.hpp"

namespace sg::structure {

// Orthotropic lamina in plane stress (axis 1 along the grain), plus the transverse shear moduli.
struct PlateMaterial {
  double E1 = 1, E2 = 1, G12 = 0.5, nu12 = 0;  // [Pa], ν12 = −ε2/ε1 for σ1 loading
  double G13 = 0.5, G23 = 0.5;                 // transverse shear moduli [Pa]
  double rho = 1;                              // density [kg/m³]
  double grain_angle = 0;  // angle from the x axis to axis 1, counter-clockwise toward y [rad]
  double shear_factor = 5.0 / 6.0;  // κ of the Mindlin shear energy
};

// Isotropic material as a PlateMaterial (G = E / 2(1 + ν)).
PlateMaterial isotropic_material(double E, double nu, double rho);

// AGARD 445.6 weakened model 3 (data/agard445_structure.csv): E1 = 3.151e9,
// E2 = 0.4162e9, G12 = G13 = G23 = 0.4392e9 Pa, ν12 = 0.31, ρ = 381.98 kg/m³; grain along the
// swept quarter-chord line (45°, i.e. the direction (1, 1)/√2 in x streamwise, y spanwise).
PlateMaterial agard445_weakened_material();

// Plane-stress stiffness Q̄ in (x, y) with engineering shear strain (σ = Q̄ ε, ε = (εx, εy, γxy)):
// Q in the material axes, Q11 = E1/(1−ν12ν21), Q22 = E2/(1−ν12ν21), Q12 = ν12 Q22, Q66 = G12,
// ν21 = ν12 E2/E1, rotated by the grain angle θ (Jones, Mechanics of Composite Materials,
// eq. 2.85).
Eigen::Matrix3d plane_stress_stiffness(const PlateMaterial& m);
// Transverse shear moduli in (x, y): R diag(G13, G23) Rᵀ, R = [cos θ −sin θ; sin θ cos θ].
Eigen::Matrix2d transverse_shear_moduli(const PlateMaterial& m);

// Quadrilateral mesh of the plate's mid-plane; quads counter-clockwise in (x, y).
struct QuadMesh {
  std::vector<std::array<double, 2>> xy;
  std::vector<std::array<int, 4>> quads;
};
// nx × ny rectangles on [0, a] × [0, b]; node (i, j) is j(nx+1) + i.
QuadMesh rectangle_mesh(double a, double b, int nx, int ny);
// The same mesh rotated by `angle` about the origin (for invariance tests).
QuadMesh rotated(const QuadMesh& mesh, double angle);

// Trapezoidal wing planform: leading edge from (0, 0) to (tip_le_x, semispan), streamwise chords.
struct Trapezoid {
  double root_chord = 1, tip_chord = 1, semispan = 1, tip_le_x = 0;
  double le_x(double y) const { return tip_le_x * y / semispan; }
  double chord(double y) const { return root_chord + (tip_chord - root_chord) * y / semispan; }
  // Sweep angle of the chord fraction s line, from the y axis toward +x [rad].
  double sweep(double s) const;
};
// AGARD 445.6 planform of the reference structural grid (agard445_modes/nodes.csv): root chord
// 0.557784 m, tip chord 0.368194 m, semispan 0.762 m, tip leading edge x = 0.809396 m.
Trapezoid agard445_planform();
// Structured mesh: node (i, j), i = 0..n_chord (uniform in chord fraction), j = 0..n_span
// (uniform in span), index j(n_chord+1) + i, at (le_x(y) + (i/n_chord) c(y), y).
QuadMesh trapezoid_mesh(const Trapezoid& p, int n_chord, int n_span);

// Degrees of freedom per node: w (normal deflection) and the rotations βx, βy of the Mindlin
// kinematics u = z βx, v = z βy (so γxz = w,x + βx, γyz = w,y + βy).
enum PlateDof : int { kW = 0, kBetaX = 1, kBetaY = 2 };
inline int plate_dof(int node, PlateDof d) {
  return 3 * node + d;
}

using Thickness = std::function<double(double x, double y)>;

struct PlateProblem {
  QuadMesh mesh;
  Thickness thickness;
  PlateMaterial material;
  std::vector<int> fixed_dofs;  // plate_dof(node, d) held at zero
};

using Mat12 = Eigen::Matrix<double, 12, 12>;
// MITC4 element stiffness and consistent mass (element DOFs: node a = 0..3, 3a + PlateDof),
// 3×3 Gauss quadrature (the thickness varies inside the element):
//   K = ∫ B_bᵀ (t³/12 Q̄) B_b + B_sᵀ (κ t G_s) B_s dA,  κ = (βx,x, βy,y, βx,y + βy,x),
//   γ = J⁻¹ (γ_ξ, γ_η) with the covariant shear strains tied at the edge midpoints:
//   γ_ξ = ½(1−η) γ_ξ(0,−1) + ½(1+η) γ_ξ(0,1),  γ_η = ½(1−ξ) γ_η(−1,0) + ½(1+ξ) γ_η(1,0),
//   M = ∫ ρ t Nᵀ N (w) + ρ t³/12 Nᵀ N (βx, βy) dA.
void mitc4_element(const std::array<std::array<double, 2>, 4>& xy, const Thickness& thickness,
                   const PlateMaterial& mat, Mat12& K, Mat12& M);

struct PlateModes {
  std::vector<double> freq_hz;  // ascending
  Eigen::MatrixXd shapes;  // 3·n_nodes × n_modes, φᵀ M φ = I (kg·m² units), 0 at fixed DOFs
  double mass = 0;         // ∫ ρ t dA [kg]
  int n_free_dofs = 0;
};

// First n_modes natural modes of K φ = ω² M φ. Sign: the largest |w| of each mode is positive.
// Throws sg::InputError if the problem is singular (not enough constraints) or n_modes too large.
PlateModes plate_modes(const PlateProblem& problem, int n_modes);

// Deflection w of the DOF vector `dofs` at the points (x, y of each Vec3), interpolated with the
// bilinear shape functions of the element that contains the point. Throws sg::InputError for a
// point outside the mesh by more than 1% of the element size (points within it are
// projected onto the element edge: tabulated coordinates are rounded).
std::vector<double> plate_deflection(const QuadMesh& mesh, const Eigen::VectorXd& dofs,
                                     const std::vector<Vec3>& points);

// The AGARD 445.6 weakened wing as a plate.
struct Agard445PlateSpec {
  Trapezoid planform = agard445_planform();
  PlateMaterial material = agard445_weakened_material();
  std::string airfoil = "65A004";           // streamwise section: t = 2 y_t(x/c) c
  int n_chord = 40, n_span = 40;            // n_chord a multiple of 10 puts nodes at the clamp ends
  double clamp_from = 0.2, clamp_to = 0.8;  // clamped root chord fractions (reference nodes 3..9)
  int n_modes = 4;
};
// Thickness t(x, y) = 2 y_t(s) c(y), s = (x − le_x(y))/c(y), y_t of the named section.
Thickness wing_thickness(const Trapezoid& planform, const std::string& airfoil);
PlateProblem agard445_plate_problem(const Agard445PlateSpec& spec);
// Modes of the plate, as a modal model at `nodes` (x streamwise, y spanwise, z normal, the
// reference file frame): shape (0, 0, w), generalised mass 1, damping 0, names "plate mode k".
ModalModel agard445_modal_model(const Agard445PlateSpec& spec, const std::vector<Vec3>& nodes,
                                PlateModes* modes_out = nullptr);

// Modal assurance criterion MAC = (aᵀb)² / ((aᵀa)(bᵀb)) ∈ [0, 1].
double mac(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace sg::structure
