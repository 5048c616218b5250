// Thin-plate spline transfer: linear fields exactly at arbitrary targets, interpolation at the
// sources, the virtual-work identity ⟨H u_s, F_t⟩ = ⟨u_s, Hᵀ F_t⟩, plane choice, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "core/error.hpp"
#include "structure/interpolation.hpp"
#include "structure/modal.hpp"

namespace {

using namespace sg;
using namespace sg::structure;

// Scattered sources on a swept trapezoid (x streamwise, y span, z = 0) and targets off the nodes,
// some outside the source hull (extrapolation of a linear field must still be exact).
std::vector<Vec3> scatter(int n, unsigned seed, double margin) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-margin, 1 + margin);
  std::vector<Vec3> p;
  for (int k = 0; k < n; ++k) {
    const double s = u(gen), eta = u(gen);
    p.push_back({0.8 * eta + s * (0.56 - 0.19 * eta), 0.762 * eta, 0});
  }
  return p;
}

Vec3 linear_field(const Vec3& p) {
  return {0.3 + 2 * p.x - 1.5 * p.y, -1 + 0.25 * p.x + 4 * p.y, 7 - 3 * p.x + 0.5 * p.y};
}

TEST(StructureTps, ReproducesLinearFieldsExactly) {
  const auto src = scatter(80, 1, 0), tgt = scatter(200, 2, 0.2);
  std::vector<Vec3> us;
  for (const auto& p : src) us.push_back(linear_field(p));
  for (double lambda : {0.0, 1e-3, 1.0}) {
    const auto H = tps_transfer_matrix(src, tgt, {{0, 1}, lambda});
    ASSERT_EQ(H.rows(), 200);
    ASSERT_EQ(H.cols(), 80);
    const auto ut = transfer(H, us);
    double err = 0;
    for (std::size_t t = 0; t < tgt.size(); ++t)
      err = std::max(err, norm(ut[t] - linear_field(tgt[t])));
    EXPECT_LT(err, 1e-10) << "lambda " << lambda;
  }
}

TEST(StructureTps, InterpolatesAtSources) {
  const auto src = scatter(60, 3, 0);
  const auto H = tps_transfer_matrix(src, src);
  EXPECT_LT((H - Eigen::MatrixXd::Identity(60, 60)).cwiseAbs().maxCoeff(), 1e-10);
  // With smoothing the spline no longer interpolates (but rows still sum to 1).
  const auto Hs = tps_transfer_matrix(src, src, {{0, 1}, 0.1});
  EXPECT_GT((Hs - Eigen::MatrixXd::Identity(60, 60)).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((Hs.rowwise().sum().array() - 1).abs().maxCoeff(), 1e-12);
}

TEST(StructureTps, VirtualWorkIdentity) {
  const auto src = scatter(50, 4, 0), tgt = scatter(300, 5, 0);
  const auto H = tps_transfer_matrix(src, tgt);
  std::mt19937 gen(6);
  std::normal_distribution<double> n01;
  std::vector<Vec3> us(src.size()), Ft(tgt.size());
  for (auto& u : us) u = {n01(gen), n01(gen), n01(gen)};
  for (auto& f : Ft) f = {n01(gen), n01(gen), n01(gen)};
  const auto ut = transfer(H, us);
  const auto Fs = transfer_transpose(H, Ft);
  double w_fluid = 0, w_struct = 0, scale = 0;
  for (std::size_t t = 0; t < tgt.size(); ++t)
    w_fluid += dot(ut[t], Ft[t]), scale += norm(ut[t]) * norm(Ft[t]);
  for (std::size_t s = 0; s < src.size(); ++s) w_struct += dot(us[s], Fs[s]);
  EXPECT_NEAR(w_fluid, w_struct, 1e-13 * scale);
  // Constant fields are reproduced, so the total force is conserved: Σ F_s = Σ F_t.
  Vec3 sum_s, sum_t;
  for (const auto& f : Fs) sum_s += f;
  for (const auto& f : Ft) sum_t += f;
  EXPECT_LT(norm(sum_s - sum_t), 1e-10 * norm(sum_t));
}

TEST(StructureTps, PlaneAxesAndModalModel) {
  const std::filesystem::path ref = std::filesystem::path(STILLGRID_DATA_DIR) / "agard445_modes";
  const ModalModel file = read_modal(ref);
  const auto tgt = scatter(100, 7, 0);
  const ModalModel a = interpolate_modes(file, tgt, {{0, 1}, 0});
  // The same in the CFD frame (planform = x, z plane) gives the same shapes, permuted.
  std::vector<Vec3> tgt_cfd;
  for (const auto& p : tgt) tgt_cfd.push_back({p.x, p.z, p.y});
  const ModalModel b = interpolate_modes(to_frame(file, kFileToCfd), tgt_cfd, {{0, 2}, 0});
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(b.modes[k].freq_hz, file.modes[k].freq_hz);
    for (std::size_t t = 0; t < tgt.size(); ++t) {
      EXPECT_NEAR(a.modes[k].shape[t].z, b.modes[k].shape[t].y, 1e-12);
    }
  }
  // Leave-one-out on the reference bending mode: the spline through the other 120 nodes
  // predicts the tip value within 1 % of the tip deflection (smooth field).
  std::vector<Vec3> nodes(file.nodes.begin(), file.nodes.end() - 1);
  std::vector<Vec3> u(file.modes[0].shape.begin(), file.modes[0].shape.end() - 1);
  const auto H = tps_transfer_matrix(nodes, {file.nodes.back()});
  const double pred = transfer(H, u)[0].z, exact = file.modes[0].shape.back().z;
  EXPECT_NEAR(pred, exact, 0.01 * exact);
}

TEST(StructureTps, Errors) {
  const std::vector<Vec3> line = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}, {3, 3, 0}};
  try {
    tps_transfer_matrix(line, line);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tps_transfer_matrix({{0, 0, 0}, {1, 0, 0}}, line), InputError);
  EXPECT_THROW(tps_transfer_matrix(line, line, {{1, 1}, 0}), InputError);
  EXPECT_THROW(tps_transfer_matrix(scatter(10, 1, 0), line, {{0, 1}, -1}), InputError);
  // Coplanar points in the wrong plane (x, z): collinear there.
  EXPECT_THROW(tps_transfer_matrix(scatter(10, 1, 0), line, {{0, 2}, 0}), InputError);
  // Two skins: point 7 again, 0.1 above the plane; the smoothing spline takes them.
  std::vector<Vec3> skins = scatter(10, 1, 0);
  skins.push_back(skins[6] + Vec3{0, 0, 0.1});
  try {
    tps_transfer_matrix(skins, line);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("source points 7 and 11 (counted from 1) lie at the same "
                                         "place in the plane of axes 0,1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(tps_transfer_matrix(skins, line, {{0, 1}, 1e-6}));
}

}  // namespace
