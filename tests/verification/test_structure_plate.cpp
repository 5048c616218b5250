// Orthotropic MITC4 plate: convergence against classical plate formulas (isotropic and specially
// orthotropic simply supported rectangles, a narrow cantilever against beam theory), invariance
// under a rotation of mesh and grain together, and the AGARD 445.6 weakened wing against the
// reference modal model (frequencies and MAC, docs/structure.md §5).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <vector>

#include "structure/modal.hpp"
#include "structure/plate.hpp"

namespace {

using namespace sg;
using namespace sg::structure;
constexpr double kPi = std::numbers::pi;

// "Hard" simple support on all edges of [0, a] × [0, b]: w = 0 and the rotation along the edge
// (βy on x = const, βx on y = const) = 0, the Kirchhoff support without a Mindlin boundary layer.
PlateProblem ss_rectangle(double a, double b, int nx, int ny, double h, const PlateMaterial& mat) {
  PlateProblem pb;
  pb.mesh = rectangle_mesh(a, b, nx, ny);
  pb.thickness = [h](double, double) { return h; };
  pb.material = mat;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const int n = j * (nx + 1) + i;
      const bool xe = i == 0 || i == nx, ye = j == 0 || j == ny;
      if (xe || ye) pb.fixed_dofs.push_back(plate_dof(n, kW));
      if (xe) pb.fixed_dofs.push_back(plate_dof(n, kBetaY));
      if (ye) pb.fixed_dofs.push_back(plate_dof(n, kBetaX));
    }
  return pb;
}

// Kirchhoff, specially orthotropic (D16 = D26 = 0), simply supported:
//   ρh ω² = π⁴ [D11 (m/a)⁴ + 2(D12 + 2D66)(m/a)²(n/b)² + D22 (n/b)⁴].
double ss_frequency(const PlateMaterial& mat, double a, double b, double h, int m, int n) {
  const Eigen::Matrix3d D = h * h * h / 12 * plane_stress_stiffness(mat);
  const double p = m / a, q = n / b;
  const double w2 = std::pow(kPi, 4) *
                    (D(0, 0) * std::pow(p, 4) + 2 * (D(0, 1) + 2 * D(2, 2)) * p * p * q * q +
                     D(1, 1) * std::pow(q, 4)) /
                    (mat.rho * h);
  return std::sqrt(w2) / (2 * kPi);
}

TEST(StructurePlate, SimplySupportedIsotropicConvergesWithOrder2) {
  const PlateMaterial mat = isotropic_material(70e9, 0.3, 2700);
  const double a = 1, b = 1, h = 0.002;  // h/a = 0.002: Mindlin effects ~1e-5
  const double f11 = ss_frequency(mat, a, b, h, 1, 1), f12 = ss_frequency(mat, a, b, h, 1, 2);
  double e_prev = 0;
  for (int n : {8, 16, 32}) {
    const PlateModes pm = plate_modes(ss_rectangle(a, b, n, n, h, mat), 3);
    const double e11 = std::abs(pm.freq_hz[0] / f11 - 1), e12 = std::abs(pm.freq_hz[1] / f12 - 1);
    std::printf("  %2dx%2d: f11 %.5f (Kirchhoff %.5f, err %.2e), f12 %.5f (%.5f, err %.2e)\n", n, n,
                pm.freq_hz[0], f11, e11, pm.freq_hz[1], f12, e12);
    EXPECT_NEAR(pm.freq_hz[1], pm.freq_hz[2], 1e-9 * f12);  // (1,2) and (2,1) are degenerate
    if (e_prev > 0) {
      const double order = std::log2(e_prev / e11);
      std::printf("         observed order %.2f\n", order);
      EXPECT_GT(order, 1.8);
    }
    e_prev = e11;
    if (n == 32) {
      EXPECT_LT(e11, 2e-3);
      EXPECT_LT(e12, 5e-3);
    }
  }
}

TEST(StructurePlate, SimplySupportedOrthotropicMatchesClassicalFormula) {
  PlateMaterial mat = agard445_weakened_material();
  mat.grain_angle = 0;  // specially orthotropic: grain along x
  const double a = 1.0, b = 0.6, h = 0.004;
  const PlateModes p1 = plate_modes(ss_rectangle(a, b, 30, 18, h, mat), 4);
  const PlateModes p2 = plate_modes(ss_rectangle(a, b, 60, 36, h, mat), 4);
  // The first modes, identified by their (m, n) from the formula in ascending order.
  std::vector<double> f;
  for (int m = 1; m <= 4; ++m)
    for (int n = 1; n <= 4; ++n) f.push_back(ss_frequency(mat, a, b, h, m, n));
  std::sort(f.begin(), f.end());
  for (int k = 0; k < 4; ++k) {
    const double e1 = std::abs(p1.freq_hz[k] / f[k] - 1), e2 = std::abs(p2.freq_hz[k] / f[k] - 1);
    std::printf("  mode %d: %.4f / %.4f Hz (30x18 / 60x36; formula %.4f), observed order %.2f\n",
                k + 1, p1.freq_hz[k], p2.freq_hz[k], f[k], std::log2(e1 / e2));
    EXPECT_LT(e2, 4e-3);
    EXPECT_GT(std::log2(e1 / e2), 1.8);
  }
}

TEST(StructurePlate, NarrowCantileverMatchesBeamTheory) {
  // ν = 0 strip, L = 1, width 0.05, h = 0.004: f1 = (1.8751²/2π) √(EI/(ρA L⁴)), I = b h³/12.
  const PlateMaterial mat = isotropic_material(200e9, 0.0, 7800);
  const double L = 1, w = 0.05, h = 0.004;
  PlateProblem pb;
  pb.mesh = rectangle_mesh(L, w, 40, 2);
  pb.thickness = [h](double, double) { return h; };
  pb.material = mat;
  for (int j = 0; j <= 2; ++j)
    for (PlateDof d : {kW, kBetaX, kBetaY}) pb.fixed_dofs.push_back(plate_dof(j * 41, d));
  const PlateModes pm = plate_modes(pb, 2);
  const double beam =
      1.8751 * 1.8751 / (2 * kPi) * std::sqrt(200e9 * h * h / 12 / (7800 * L * L * L * L));
  std::printf("  cantilever f1 %.4f Hz, beam theory %.4f Hz; mass %.5f kg\n", pm.freq_hz[0], beam,
              pm.mass);
  EXPECT_NEAR(pm.freq_hz[0], beam, 3e-3 * beam);
  EXPECT_NEAR(pm.mass, 7800 * L * w * h, 1e-12);
}

TEST(StructurePlate, RotatingMeshAndGrainTogetherChangesNothing) {
  // Trapezoid clamped at the root, grain 45°; the same rotated by 30° with grain 75°.
  Agard445PlateSpec spec;
  spec.n_chord = 10, spec.n_span = 10;
  const PlateProblem pb = agard445_plate_problem(spec);
  PlateProblem rot = pb;
  const double angle = kPi / 6;
  rot.mesh = rotated(pb.mesh, angle);
  rot.material.grain_angle += angle;
  const Thickness t0 = pb.thickness;
  rot.thickness = [t0, angle](double x, double y) {
    return t0(std::cos(angle) * x + std::sin(angle) * y,
              -std::sin(angle) * x + std::cos(angle) * y);
  };
  const PlateModes a = plate_modes(pb, 4), b = plate_modes(rot, 4);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a.freq_hz[k], b.freq_hz[k], 1e-8 * a.freq_hz[k]);
  EXPECT_NEAR(a.mass, b.mass, 1e-12);
}

// AGARD 445.6 weakened wing vs the reference modal model (Yates' calculated frequencies and the
// AeroFoam shapes, uz at the 121 structural nodes).
TEST(StructurePlate, Agard445AgainstReferenceModes) {
  const std::filesystem::path dir = std::filesystem::path(STILLGRID_DATA_DIR) / "agard445_modes";
  const ModalModel ref = read_modal(dir);

  Agard445PlateSpec spec;  // default mesh 40 x 40
  PlateModes pm;
  const ModalModel plate = agard445_modal_model(spec, ref.nodes, &pm);
  Agard445PlateSpec coarse = spec;
  coarse.n_chord = coarse.n_span = 20;
  const PlateModes pc = plate_modes(agard445_plate_problem(coarse), 4);

  std::printf("  AGARD 445.6 plate, %dx%d MITC4, %d free DOFs, mass %.4f kg\n", spec.n_chord,
              spec.n_span, pm.n_free_dofs, pm.mass);
  std::printf("  mode  f_plate[Hz]  f_ref[Hz]   diff    f(20x20)  MAC\n");
  for (int k = 0; k < 4; ++k) {
    std::vector<double> a, b;
    for (const auto& u : plate.modes[k].shape) a.push_back(u.z);
    for (const auto& u : ref.modes[k].shape) b.push_back(u.z);
    const double f = plate.modes[k].freq_hz, fr = ref.modes[k].freq_hz, m = mac(a, b);
    std::printf("  %d     %9.4f   %9.4f   %+5.2f%%  %9.4f  %.4f\n", k + 1, f, fr,
                100 * (f / fr - 1), pc.freq_hz[k], m);
    // Shapes: the target.
    EXPECT_GE(m, 0.95) << "mode " << k + 1;
    // Mesh convergence: 20x20 → 40x40 changes each frequency by well under 1 %.
    EXPECT_LT(std::abs(pc.freq_hz[k] / f - 1), 0.01) << "mode " << k + 1;
    // Frequencies: bending modes 1 and 3 meet the 3 % target. The torsion modes 2 and 4 come out
    // 4–5 % high with the given orthotropic data; the 3D solid model these data belong to gives
    // 40.3 and 97.7 Hz (+5.6 %, +6.7 %, data/README.md), so 6 % is the honest bound.
    const double tol = (k == 0 || k == 2) ? 0.03 : 0.06;
    EXPECT_LT(std::abs(f / fr - 1), tol) << "mode " << k + 1;
  }

  // The plate modes in the modal format read back as written.
  const auto out = std::filesystem::temp_directory_path() /
                   ("sg_structure_plate_modes_" + std::to_string(::getpid()));
  write_modal(plate, out);
  const ModalModel back = read_modal(out);
  ASSERT_EQ(back.modes.size(), 4u);
  EXPECT_EQ(back.modes[1].freq_hz, plate.modes[1].freq_hz);
  EXPECT_EQ(back.modes[3].shape[120].z, plate.modes[3].shape[120].z);
  std::filesystem::remove_all(out);
}

}  // namespace
