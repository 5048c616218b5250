// A pulse run of the reduced-order route (driver/rom.hpp) as `stillgrid rom` sets it up, on the
// coarse AGARD 445.6 wing grid: while the pulse moves the wall, the dual-time inner iterations
// must converge the loads (the case's own force tolerance, made for coupled runs, stopped them
// after 3 cycles at 0.2–0.5 orders of residual drop, and the identified GAF then missed 5 % of the
// forces). Broken by hand: without the force tolerance of pulse_run_sets the steps of the pulse
// take 3 cycles and 0.2–0.5 orders, and the test fails.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "../support/child.hpp"
#include "../support/outputs.hpp"
#include "../support/scratch.hpp"
#include "driver/rom.hpp"
#include "driver/run.hpp"
#include "io/checkpoint.hpp"
#include "par/dispatch.hpp"

namespace {

using sg::testing::ScratchDirTest;

class RomPulseRun : public ScratchDirTest {};

const std::vector<std::string> kCoarse = {
    "grid.ni=48",        "grid.n_wake=8",      "grid.nj=8",   "grid.n_span=4",
    "grid.n_outboard=4", "multigrid.levels=2", "solver.cfl=4"};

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
  const std::vector<std::string>& coarse = kCoarse;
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
  // One steady start per Mach number, which every pulse run started from.
  EXPECT_TRUE(sg::testing::run_summary(path("full/M0.960/steady")).value("steady_only", false));
  for (int j = 1; j <= 4; ++j)
    EXPECT_EQ(nlohmann::json::parse(
                  sg::testing::read_text(path("full/M0.960/pulse_mode" + std::to_string(j)) +
                                         "/summary.json"))
                  .value("steady_start", ""),
              path("full/M0.960/steady"));
}

TEST_F(RomPulseRun, APulseRunFromTheSharedSteadyStartIsTheSameBits) {
  // `stillgrid rom` computes each Mach number's steady flow once (a run with steady_only) and
  // starts the pulse runs from it (steady_start): a pulse run must come out as the one that
  // computes its own steady start, to the bit, so that routes run before and after are the same.
  // The settings that only the unsteady stage reads may differ (the pulse mode here); one that
  // the steady stage reads may not, and neither may the checkpoint of an unsteady stage.
  sg::driver::RomOptions o;
  o.case_path = STILLGRID_SOURCE_DIR "/cases/agard445";
  o.overrides = kCoarse;
  o.overrides.push_back("solver.residual_drop=3");
  o.duration = 0.012;  // 7 steps
  sg::driver::RunOptions r;
  r.case_path = o.case_path;
  r.quiet = true;
  r.overrides = sg::driver::pulse_run_sets(o, 0.96, 2);
  r.output = path("own");
  ASSERT_EQ(sg::driver::run_case(r), 0);
  sg::driver::RunOptions st = r;
  st.overrides = sg::driver::pulse_run_sets(o, 0.96, 0);
  st.output = path("steady");
  st.steady_only = true;
  ASSERT_EQ(sg::driver::run_case(st), 0);
  EXPECT_FALSE(std::filesystem::exists(path("steady") + "/history.csv"));  // no unsteady stage
  sg::driver::RunOptions shared = r;
  shared.output = path("shared");
  shared.steady_start = path("steady");
  ASSERT_EQ(sg::driver::run_case(shared), 0);
  for (const char* f : {"history.csv", "steady_history.csv", "surface.csv"}) {
    const auto a = sg::testing::csv_rows(path("own/") + f),
               b = sg::testing::csv_rows(path("shared/") + f);
    EXPECT_GT(a.size(), 5u) << f;
    EXPECT_EQ(a, b) << f;
  }
  EXPECT_EQ(sg::testing::run_summary(path("own")).dump(1),
            sg::testing::run_summary(path("shared")).dump(1));
  EXPECT_EQ(nlohmann::json::parse(sg::testing::read_text(path("shared/summary.json")))
                .value("steady_start", ""),
            path("steady"));

  sg::driver::RunOptions other = shared;
  other.output = path("other");
  other.overrides.push_back("solver.cfl=3");
  const std::string msg = sg::testing::error_of([&] { sg::driver::run_case(other); });
  EXPECT_NE(msg.find("solver.cfl = 4 there, 3 here"), std::string::npos) << msg;
  other.overrides.pop_back();
  other.steady_start = path("nowhere");
  const std::string none = sg::testing::error_of([&] { sg::driver::run_case(other); });
  EXPECT_NE(none.find("expected the output directory of a run with --steady-only"),
            std::string::npos)
      << none;
  other.steady_start = path("own");
  const std::string late = sg::testing::error_of([&] { sg::driver::run_case(other); });
  EXPECT_NE(late.find("after physical step 7"), std::string::npos) << late;
}

// `stillgrid rom` as a child process (one thread per run, two runs at a time), output to `log`.
pid_t start_rom(const std::string& out, const std::string& log) {
  std::vector<std::string> args = {"rom",        STILLGRID_SOURCE_DIR "/cases/agard445",
                                   "--machs",    "0.96",
                                   "--range",    "0.2,0.8",
                                   "--duration", "0.1",
                                   "-j",         "2",
                                   "--output",   out};
  for (const auto& s : kCoarse) args.insert(args.end(), {"--set", s});
  for (const char* s :
       {"solver.residual_drop=3", "output.checkpoint_every=20", "output.cgns=false"})
    args.insert(args.end(), {"--set", s});
  return sg::testing::start_stillgrid(args, log);
}

using sg::testing::wait_child;

TEST_F(RomPulseRun, AnEditedCaseFileRunsTheRouteAgainAndACommentDoesNot) {
  // The runs' records hold the case's resolved settings, not only the overrides.
  namespace fs = std::filesystem;
  fs::create_directories(path("case"));
  const std::string text = sg::testing::read_text(STILLGRID_SOURCE_DIR "/cases/agard445/case.toml");
  std::ofstream(path("case/case.toml")) << text;
  sg::driver::RomOptions o;
  o.case_path = path("case");
  o.machs = "0.96";
  o.duration = 0.02;  // 12 steps: the fit's least
  o.vf_range = {0.2, 0.8};
  o.output = path("route");
  o.overrides = kCoarse;
  o.overrides.insert(o.overrides.end(), {"solver.max_cycles=3", "aeroelastic.n_modes=2"});
  const std::string run = path("route/M0.960/pulse_mode2/summary.json");
  sg::driver::run_rom(o);  // the 3-cycle steady start: a warning, not an error
  const auto first = fs::last_write_time(run);
  std::ofstream(path("case/case.toml"), std::ios::app) << "# a comment changes no setting\n";
  sg::driver::run_rom(o);
  EXPECT_EQ(fs::last_write_time(run), first);  // reused
  const std::size_t at = text.find("alpha_deg = 0.0");
  ASSERT_NE(at, std::string::npos);
  std::string edited = text;
  edited.replace(at, 15, "alpha_deg = 0.5");
  std::ofstream(path("case/case.toml")) << edited;
  sg::driver::run_rom(o);
  EXPECT_NE(fs::last_write_time(run), first);  // run again
  EXPECT_NEAR(sg::testing::run_summary(path("route/M0.960/steady")).value("alpha_deg", 0.0), 0.5,
              1e-12);
}

TEST_F(RomPulseRun, AStoppedRouteGoesOnFromItsRunsCheckpoints) {
  // SIGTERM to `rom` while its pulse runs march: it passes the signal on, waits for them to stop
  // with their checkpoints, and exits 143; the same command then restarts them from those
  // checkpoints (not from scratch) and gives the route of one that was never stopped, to the
  // bit. Before, the stopped runs were run again from their start (an hour each on the finest
  // grids), and `rom` did not wait for them. The steady start, alone before the pulse runs, has
  // the threads of both slots, and the route is the one of `rom -j 1` on one thread.
  const std::string ref = path("ref"), out = path("stopped");
  ASSERT_EQ(wait_child(start_rom(ref, path("ref.log"))), 0)
      << sg::testing::read_text(path("ref.log"));
  EXPECT_EQ(sg::testing::run_summary(ref + "/M0.960/steady").value("threads", 0), 2);
  sg::driver::RomOptions o;
  o.case_path = STILLGRID_SOURCE_DIR "/cases/agard445";
  o.machs = "0.96";
  o.vf_range = {0.2, 0.8};
  o.duration = 0.1;
  o.overrides = kCoarse;
  o.overrides.insert(o.overrides.end(),
                     {"solver.residual_drop=3", "output.checkpoint_every=20", "output.cgns=false"});
  o.output = path("serial");
  const int threads = sg::par::threads();
  sg::par::set_threads(1);
  ASSERT_EQ(sg::driver::run_rom(o), 0);
  sg::par::set_threads(threads);
  EXPECT_EQ(sg::testing::csv_rows(ref + "/boundary.csv"),
            sg::testing::csv_rows(path("serial") + "/boundary.csv"));
  const pid_t pid = start_rom(out, path("first.log"));
  const std::string ck = out + "/M0.960/pulse_mode1/checkpoint.bin";
  bool marching = false;
  for (int n = 0; n < 60000 && !marching; ++n) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "rom ended before the signal:\n"
                                                 << sg::testing::read_text(path("first.log"));
    if (std::filesystem::exists(ck)) {
      try {
        const sg::Checkpoint c = sg::read_checkpoint(ck);
        marching = c.unsteady && c.state.step >= 2;
      } catch (const std::exception&) {  // replaced while read
      }
    }
    if (!marching) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(marching);
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_child(pid), 143) << sg::testing::read_text(path("first.log"));
  const auto stopped = sg::testing::run_summary(out + "/M0.960/pulse_mode1");
  EXPECT_EQ(stopped.value("stopped", ""), "SIGTERM") << stopped.dump(1);

  ASSERT_EQ(wait_child(start_rom(out, path("second.log"))), 0)
      << sg::testing::read_text(path("second.log"));
  const std::string second = sg::testing::read_text(path("second.log"));
  EXPECT_NE(second.find("pulse_mode1 (restarted from its checkpoint)"), std::string::npos)
      << second;
  EXPECT_EQ(sg::testing::csv_rows(ref + "/boundary.csv"),
            sg::testing::csv_rows(out + "/boundary.csv"));
  for (int j = 1; j <= 4; ++j) {
    const std::string d = "/M0.960/pulse_mode" + std::to_string(j);
    EXPECT_EQ(sg::testing::run_summary(ref + d).dump(1), sg::testing::run_summary(out + d).dump(1))
        << d;
    const auto a = sg::testing::csv_rows(ref + d + "/history.csv");
    EXPECT_GT(a.size(), 50u);
    EXPECT_EQ(a, sg::testing::csv_rows(out + d + "/history.csv")) << d;
  }
}

}  // namespace
