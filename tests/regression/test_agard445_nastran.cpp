// AGARD 445.6 from NASTRAN-format modes: a short coupled run (coarse wing grid, 12 physical steps)
// with the modes of data/agard445_nastran (.f06 + bulk data, punch + bulk data) against the same
// run with data/agard445_modes. With the .f06 the modal model is the same bit for bit (7 printed
// digits, the data have 6), so the runs are too; with the punch the frequencies come from the
// printed eigenvalue (8 digits) and the generalised coordinates agree to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/child.hpp"
#include "../support/scratch.hpp"

namespace {

namespace fs = std::filesystem;
using sg::testing::slurp;

const std::string kAgard = STILLGRID_SOURCE_DIR "/cases/agard445";

// The coarse grid of the coupled restart test: about 1.5 s per run on one core.
const std::vector<std::string> kCoarse = {"grid.ni=48",
                                          "grid.n_wake=8",
                                          "grid.nj=8",
                                          "grid.n_span=4",
                                          "grid.n_outboard=4",
                                          "multigrid.levels=2",
                                          "solver.cfl=4",
                                          "solver.max_cycles=60",
                                          "solver.residual_drop=3",
                                          "aeroelastic.duration=0.02"};

// The columns of history.csv (header first) without the wall-clock `seconds`.
std::vector<std::vector<std::string>> table(const std::string& file) {
  std::istringstream in(slurp(file));
  std::vector<std::vector<std::string>> rows;
  int skip = -1;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cols.push_back(c);
    if (rows.empty())
      for (std::size_t k = 0; k < cols.size(); ++k)
        if (cols[k] == "seconds") skip = int(k);
    if (skip >= 0) cols.erase(cols.begin() + skip);
    rows.push_back(cols);
  }
  return rows;
}

class Agard445Nastran : public sg::testing::ScratchDirTest {
 protected:
  // The run with these modes; its output directory.
  std::string run(const std::string& name, const std::vector<std::string>& modes) {
    std::vector<std::string> args = {"run", kAgard, "-q", "-o", path(name)};
    for (const auto& s : kCoarse) args.insert(args.end(), {"--set", s});
    for (const auto& s : modes) args.insert(args.end(), {"--set", s});
    const int code = sg::testing::run_stillgrid(args, path(name + ".log"));
    EXPECT_EQ(code, 0) << slurp(path(name + ".log"));
    return path(name);
  }
};

nlohmann::json aeroelastic(const std::string& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir + "/summary.json"))["aeroelastic"];
  j.erase("modes_source");
  return j;
}

}  // namespace

TEST_F(Agard445Nastran, CoupledRunFromF06AndPunchEqualsTheModalDirectory) {
  const std::string ref = run("dir", {"aeroelastic.modes=@data/agard445_modes"});
  const std::string f06 = run("f06", {"aeroelastic.modes=@data/agard445_nastran/modes.f06",
                                      "aeroelastic.nodes=@data/agard445_nastran/model.bdf"});
  const std::string pch = run("pch", {"aeroelastic.modes=@data/agard445_nastran/modes.pch",
                                      "aeroelastic.nodes=@data/agard445_nastran/model.bdf"});
  const auto a = table(ref + "/history.csv"), b = table(f06 + "/history.csv"),
             c = table(pch + "/history.csv");
  ASSERT_EQ(a.size(), 13u);  // header and 12 steps
  EXPECT_EQ(a, b);
  EXPECT_EQ(aeroelastic(ref), aeroelastic(f06)) << aeroelastic(ref).dump(1) << aeroelastic(f06);
  // The punch run: every number within 1e-6 of the largest of its column (ξ₁ ~ 1e-4).
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t k = 0; k < a[0].size(); ++k) {
    double scale = 0;
    for (std::size_t r = 1; r < a.size(); ++r)
      scale = std::max(scale, std::abs(std::stod(a[r][k])));
    for (std::size_t r = 1; r < a.size(); ++r)
      EXPECT_NEAR(std::stod(a[r][k]), std::stod(c[r][k]), 1e-6 * scale + 1e-300)
          << a[0][k] << ", step " << r;
  }
  const nlohmann::json ja = aeroelastic(ref), jc = aeroelastic(pch);
  for (const char* key : {"damping", "freq_hz", "freq_ratio"}) {
    ASSERT_EQ(ja.contains(key), jc.contains(key)) << key;
    if (ja.contains(key)) {
      EXPECT_NEAR(ja[key].get<double>(), jc[key].get<double>(), 1e-5) << key;
    }
  }
}
