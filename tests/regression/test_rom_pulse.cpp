// A pulse run of the reduced-order route (driver/rom.hpp) as `stillgrid rom` sets it up, on the
// coarse AGARD 445.6 wing grid: while the pulse moves the wall, the dual-time inner iterations
// must converge the loads (the case's own force tolerance, made for coupled runs, stopped them
// after 3 cycles at 0.2–0.5 orders of residual drop, and the identified GAF then missed 5 % of the
// forces). Broken by hand: without the force tolerance of pulse_run_sets the steps of the pulse
// take 3 cycles and 0.2–0.5 orders, and the test fails.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "../support/scratch.hpp"
#include "driver/rom.hpp"
#include "driver/run.hpp"

namespace {

using sg::testing::ScratchDirTest;

class RomPulseRun : public ScratchDirTest {};

TEST_F(RomPulseRun, InnerIterationsConvergeWhileThePulseMovesTheWall) {
  sg::driver::RomOptions o;
  o.case_path = STILLGRID_SOURCE_DIR "/cases/agard445";
  o.overrides = {"grid.ni=48",    "grid.n_wake=8",         "grid.nj=8",
                 "grid.n_span=4", "grid.n_outboard=4",     "multigrid.levels=2",
                 "solver.cfl=4",  "solver.residual_drop=4"};
  o.duration = 0.036;  // 22 steps: the pulse peaks at step 18 (6σ, σ = 3 steps)
  sg::driver::RunOptions r;
  r.case_path = o.case_path;
  r.overrides = sg::driver::pulse_run_sets(o, 0.96, 1);
  r.output = path("pulse");
  r.quiet = true;
  ASSERT_EQ(sg::driver::run_case(r), 0);
  std::ifstream in(path("pulse") + "/history.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> col;
  {
    std::stringstream hs(line);
    int k = 0;
    for (std::string c; std::getline(hs, c, ',');) col[c] = k++;
  }
  int pulse_steps = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    if (std::abs(v[col.at("xi1")]) < 0.1 * o.amplitude) continue;
    ++pulse_steps;
    EXPECT_GT(v[col.at("inner_cycles")], 3) << line;
    EXPECT_GE(v[col.at("inner_drop_orders")], 0.5) << line;
  }
  EXPECT_GE(pulse_steps, 6);
}

}  // namespace

namespace {

TEST_F(RomPulseRun, UnconvergedSteadyStartsAreNamedInRomJson) {
  // Pulse runs whose steady start stops short of its drop (3 cycles here) are listed in rom.json
  // (and a warning is printed): the model is then identified about an unconverged flow. With
  // the steady start converged the list is empty.
  sg::driver::RomOptions o;
  o.case_path = STILLGRID_SOURCE_DIR "/cases/agard445";
  o.machs = "0.96";
  o.duration = 0.036;
  o.vf_range = {0.2, 0.8};
  const std::vector<std::string> coarse = {
      "grid.ni=48",        "grid.n_wake=8",      "grid.nj=8",   "grid.n_span=4",
      "grid.n_outboard=4", "multigrid.levels=2", "solver.cfl=4"};
  const auto listed = [&](const std::string& out, const std::vector<std::string>& extra) {
    o.output = path(out);
    o.overrides = coarse;
    o.overrides.insert(o.overrides.end(), extra.begin(), extra.end());
    sg::driver::run_rom(o);
    std::ifstream in(path(out) + "/M0.960/rom.json");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    int n = 0;
    for (std::size_t p = text.find("pulse_mode"); p != std::string::npos;
         p = text.find("pulse_mode", p + 1))
      ++n;
    EXPECT_NE(text.find("unconverged_steady_starts"), std::string::npos) << text;
    return n;
  };
  EXPECT_EQ(listed("short", {"solver.max_cycles=3"}), 4);
  EXPECT_EQ(listed("full", {"solver.residual_drop=3"}), 0);
}

}  // namespace
