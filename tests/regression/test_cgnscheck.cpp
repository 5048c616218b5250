// Every CGNS file stillgrid writes passes cgnscheck (Debian cgns-convert, installed by `make
// deps`) without an error or a warning: solution.cgns of a steady run and of an aeroelastic run
// (wing grid, 3D), and the four snapshot_phase*.cgns of an unsteady run on the moving grid.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/child.hpp"
#include "../support/scratch.hpp"

namespace {

namespace fs = std::filesystem;
using sg::testing::slurp;

class Cgnscheck : public sg::testing::ScratchDirTest {
 protected:
  void run(const std::string& case_name, const std::vector<std::string>& sets,
           const std::string& out, int expect) {
    std::vector<std::string> args = {"run", STILLGRID_SOURCE_DIR "/cases/" + case_name, "-q", "-o",
                                     out};
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    ASSERT_EQ(sg::testing::run_stillgrid(args, out + ".log"), expect) << slurp(out + ".log");
  }
  // cgnscheck's verdict on `file`: its output, which must hold no WARNING or ERROR line.
  void check(const std::string& file) {
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::string log = file + ".cgnscheck";
    const int code = std::system(("cgnscheck '" + file + "' > '" + log + "' 2>&1").c_str());
    const std::string text = slurp(log);
    EXPECT_EQ(code, 0) << text;
    EXPECT_EQ(text.find("WARNING"), std::string::npos) << file << "\n" << text;
    EXPECT_EQ(text.find("ERROR"), std::string::npos) << file << "\n" << text;
    EXPECT_NE(text.find("checking complete"), std::string::npos) << text;
  }
};

bool have_cgnscheck() {
  return std::system("command -v cgnscheck > /dev/null 2>&1") == 0;
}

}  // namespace

TEST_F(Cgnscheck, EveryCgnsFileStillgridWritesPasses) {
  if (!have_cgnscheck()) GTEST_SKIP() << "cgnscheck is not installed (Debian cgns-convert)";
  const std::vector<std::string> small = {"grid.ni=64", "grid.nj=16", "grid.n_wake=8",
                                          "multigrid.levels=2", "output.cgns=true"};
  run("naca0012_steady", {small[0], small[1], small[2], small[3], small[4], "solver.max_cycles=5"},
      path("steady"), 2);
  check(path("steady") + "/solution.cgns");
  run("naca0012_ct5",
      {small[0], small[1], small[2], small[3], small[4], "solver.max_cycles=5",
       "time.steps_per_period=4", "time.periods=1", "time.inner_cycles=2",
       "wall.method=moving-grid"},
      path("ct5"), 0);
  for (const char* phase : {"000", "090", "180", "270"})
    check(path("ct5") + "/snapshot_phase" + phase + ".cgns");
  run("agard445",
      {"aeroelastic.modes=plate", "grid.ni=48", "grid.n_wake=8", "grid.nj=8", "grid.n_span=4",
       "grid.n_outboard=4", "multigrid.levels=2", "solver.cfl=4", "solver.max_cycles=5",
       "aeroelastic.duration=0.004", "output.cgns=true"},
      path("agard"), 0);
  check(path("agard") + "/solution.cgns");
}
