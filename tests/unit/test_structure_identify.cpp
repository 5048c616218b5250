// Frequency and damping identification (matrix pencil) on synthetic records with known modes:
// decaying and growing, non-zero mean, 2–4 cycles, noise, two modes; input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "structure/identify.hpp"

namespace {

using namespace sg;
using namespace sg::structure;
constexpr double kPi = std::numbers::pi;

struct Damped {
  double f, zeta, amp, phase;
};

// x(t) = mean + Σ A e^{−ζωt} cos(ω_d t + φ) + noise·σ·A_max, ω = 2πf, ω_d = ω√(1−ζ²).
std::vector<double> signal(const std::vector<Damped>& modes, double mean, double dt, int n,
                           double noise, unsigned seed = 1) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n01;
  std::vector<double> x(n, mean);
  double amax = 0;
  for (const auto& m : modes) amax = std::max(amax, m.amp);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    for (const auto& m : modes) {
      const double w = 2 * kPi * m.f, wd = w * std::sqrt(1 - m.zeta * m.zeta);
      x[k] += m.amp * std::exp(-m.zeta * w * t) * std::cos(wd * t + m.phase);
    }
    x[k] += noise * amax * n01(gen);
  }
  return x;
}

TEST(StructureIdentify, ExactOnCleanShortRecordsWithMean) {
  for (double zeta : {0.03, -0.02, 0.0, 0.2}) {
    const double f = 38.165, dt = 1 / (f * 25);  // 25 samples per cycle, 2.5 cycles
    const auto x = signal({{f, zeta, 1e-3, 0.7}}, 5e-3, dt, 63, 0);
    const IdentifiedMode id = identify_dominant(x, dt);
    EXPECT_NEAR(id.freq_hz, f, 1e-7 * f) << "zeta " << zeta;
    EXPECT_NEAR(id.zeta, zeta, 1e-8);
    EXPECT_NEAR(id.amplitude, 1e-3, 1e-10);
    EXPECT_NEAR(id.phase, 0.7, 1e-7);
    EXPECT_NEAR(id.damped_freq_hz, f * std::sqrt(1 - zeta * zeta), 1e-7 * f);
  }
}

TEST(StructureIdentify, NoisyRecords) {
  // 3 cycles, 40 samples per cycle, noise 1 % of the amplitude (σ): frequency within 0.3 %,
  // ζ within 0.004, over several noise realisations, for decaying and growing responses.
  for (double zeta : {0.02, -0.015}) {
    double ef = 0, ez = 0;
    for (unsigned seed = 1; seed <= 10; ++seed) {
      const double f = 9.6, dt = 1 / (f * 40);
      const auto x = signal({{f, zeta, 1.0, -1.1}}, 0.4, dt, 121, 0.01, seed);
      const IdentifiedMode id = identify_dominant(x, dt);
      ef = std::max(ef, std::abs(id.freq_hz / f - 1));
      ez = std::max(ez, std::abs(id.zeta - zeta));
    }
    std::printf("  zeta %+.3f, 1%% noise: max |df/f| %.2e, max |dzeta| %.2e\n", zeta, ef, ez);
    EXPECT_LT(ef, 3e-3);
    EXPECT_LT(ez, 4e-3);
  }
}

TEST(StructureIdentify, TwoModes) {
  const double dt = 1 / (91.5 * 12);  // 12 samples per cycle of the upper mode
  const std::vector<Damped> modes = {{9.6, 0.02, 1.0, 0.3}, {38.2, -0.01, 0.4, -2.0}};
  const int n = int(4 / (9.6 * dt));  // 4 cycles of the lower mode
  const auto x = signal(modes, -0.2, dt, n, 0);
  const auto id = identify_modes(x, dt, {2, true, 0.4});
  ASSERT_EQ(id.size(), 2u);
  EXPECT_NEAR(id[0].freq_hz, 9.6, 1e-7);  // dominant first
  EXPECT_NEAR(id[0].zeta, 0.02, 1e-8);
  EXPECT_NEAR(id[1].freq_hz, 38.2, 1e-6);
  EXPECT_NEAR(id[1].zeta, -0.01, 1e-8);
  EXPECT_NEAR(id[1].amplitude, 0.4, 1e-8);
  // With 0.5 % noise: both modes still within 0.5 % in frequency and 0.01 in ζ.
  const auto idn = identify_modes(signal(modes, -0.2, dt, n, 0.005, 3), dt, {2, true, 0.4});
  ASSERT_EQ(idn.size(), 2u);
  std::printf("  two modes, 0.5%% noise: f %.4f %.4f, zeta %.4f %.4f\n", idn[0].freq_hz,
              idn[1].freq_hz, idn[0].zeta, idn[1].zeta);
  EXPECT_NEAR(idn[0].freq_hz, 9.6, 5e-3 * 9.6);
  EXPECT_NEAR(idn[1].freq_hz, 38.2, 5e-3 * 38.2);
  EXPECT_NEAR(idn[0].zeta, 0.02, 0.01);
  EXPECT_NEAR(idn[1].zeta, -0.01, 0.01);
}

TEST(StructureIdentify, Errors) {
  EXPECT_THROW(identify_dominant({1, 2, 3}, 0.1), InputError);  // too few samples
  EXPECT_THROW(identify_dominant(std::vector<double>(50, 1.0), 0.0), InputError);
  std::vector<double> x = signal({{1, 0, 1, 0}}, 0, 0.05, 50, 0);
  x[7] = std::nan("");
  try {
    identify_dominant(x, 0.05);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 7"), std::string::npos) << e.what();
  }
  // A pure decay has no oscillation.
  std::vector<double> decay(60);
  for (int k = 0; k < 60; ++k) decay[k] = 2 + std::exp(-0.1 * k);
  EXPECT_THROW(identify_modes(decay, 0.1, {1, false, 0.4}).at(0), std::out_of_range);
}

}  // namespace
