// Flutter test conditions (io/conditions.hpp) and `aeroelastic.condition`: the AGARD 445.6 table
// in data/ read as it is, every row of it runnable from cases/agard445 with ρ∞ μ = 14.315 kg/m³,
// and the errors of a bad table or key.
#include "io/conditions.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "../support/scratch.hpp"
#include "io/case_setup.hpp"
#include "io/config.hpp"

using namespace sg;
using sg::testing::error_of;

namespace {
const std::string kTable = std::string(STILLGRID_DATA_DIR) + "/agard445_flutter_experiment.csv";
const std::string kCase = std::string(STILLGRID_SOURCE_DIR) + "/cases/agard445";
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(FlutterConditions, TheExperimentTableHasEightRowsWithRhoMuConstant) {
  const auto t = read_flutter_conditions(kTable);
  ASSERT_EQ(t.size(), 8u);
  const double machs[] = {0.499, 0.678, 0.901, 0.954, 0.957, 0.960, 1.072, 1.141};
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_DOUBLE_EQ(t[k].mach, machs[k]);
    ASSERT_TRUE(t[k].density);
    EXPECT_NEAR(*t[k].density * t[k].mass_ratio, 14.315, 2e-3) << t[k].mach;
    EXPECT_EQ(t[k].vf.has_value(), t[k].mach < 1) << t[k].mach;  // supersonic: not measured
  }
  EXPECT_DOUBLE_EQ(*t[5].vf, 0.3095);
  EXPECT_DOUBLE_EQ(*t[5].freq_ratio, 0.3673);
}

TEST(FlutterConditions, EveryRowRunsFromTheCaseWithItsMachAndMassRatio) {
  for (const auto& row : read_flutter_conditions(kTable)) {
    const CaseConfig c = load_case(kCase, {fmt::format("aeroelastic.condition={}", row.mach)});
    EXPECT_DOUBLE_EQ(c.flow.mach, row.mach);
    EXPECT_DOUBLE_EQ(c.aeroelastic.mass_ratio, row.mass_ratio);
    EXPECT_EQ(c.resolved.at("flow.mach"), fmt::format("{}", row.mach));
    // ρ∞ = ρμ/μ is the table's density.
    EXPECT_NEAR(aeroelastic_scales(c).rho, *row.density, 1e-4 * *row.density) << row.mach;
  }
  EXPECT_DOUBLE_EQ(load_case(kCase).flow.mach, 0.96);  // the default row
}

TEST(FlutterConditions, BadKeysAndTablesAreErrorsNamingThem) {
  EXPECT_TRUE(contains(error_of([] { load_case(kCase, {"aeroelastic.condition=0.95"}); }),
                       "aeroelastic.condition = 0.95: @data/agard445_flutter_experiment.csv has "
                       "no row with this Mach number; expected one of 0.499, 0.678"));
  EXPECT_TRUE(contains(error_of([] { load_case(kCase, {"flow.mach=0.9"}); }),
                       "flow.mach is given together with aeroelastic.condition = 0.96"));
  EXPECT_TRUE(contains(error_of([] { load_case(kCase, {"aeroelastic.rho_mu=10"}); }),
                       "rho mu = 0.06339 * 225.82"));
  // Without the table row, the numbers are the user's.
  const CaseConfig own =
      load_case(kCase, {"aeroelastic.condition=0", "flow.mach=0.9", "aeroelastic.mass_ratio=100"});
  EXPECT_DOUBLE_EQ(own.flow.mach, 0.9);
  EXPECT_DOUBLE_EQ(own.aeroelastic.mass_ratio, 100);
  const std::string dir = ::testing::TempDir() + "/sg_conditions";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.csv") << "# c\nmach,mu\n0.5,3\n";
  EXPECT_TRUE(contains(error_of([&] { read_flutter_conditions(dir + "/bad.csv"); }),
                       "line 2: the header needs the columns 'mach' and 'mass_ratio'"));
  std::ofstream(dir + "/bad.csv") << "mach,mass_ratio\n0.5,x\n";
  EXPECT_TRUE(contains(error_of([&] { read_flutter_conditions(dir + "/bad.csv"); }),
                       "line 2: column 'mass_ratio' = 'x' is not a number"));
  EXPECT_TRUE(contains(error_of([&] { read_flutter_conditions(dir + "/none.csv"); }),
                       "none.csv: cannot read"));
}
