// The flutter sweep (`stillgrid flutter`): the --vf list, the job plan, classification and reuse of
// runs, the damping zero crossing and the summary, without the solver; then the sweep itself with
// a stand-in for `stillgrid run` (a shell script that prints step lines and writes summary.json):
// parallel runs, progress lines, reuse, restart after SIGINT, a diverged and a failed run; and the
// real executable refusing bad input (a child with an unknown key, a bad --vf).
#include "driver/flutter.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "../support/scratch.hpp"

namespace {

using namespace sg::driver;
using nlohmann::json;
using sg::testing::error_of;
namespace fs = std::filesystem;

json summary_for(double vf, std::optional<double> zeta, double freq_ratio = 0.6) {
  json ae = {{"vf", vf},
             {"mach", 0.5},
             {"mass_ratio", 60.0},
             {"omega_alpha", 10},
             {"freq_hz", 1.2},
             {"freq_ratio", freq_ratio},
             {"modes", json::array({{{"mode", 1}, {"zeta", 0.0}, {"freq_hz", 1.2}}})}};
  ae["damping"] = zeta ? json(*zeta) : json(nullptr);
  return {{"converged", true}, {"mach", 0.5}, {"aeroelastic", ae}};
}

FlutterRun ok(double vf, double zeta, double fr = 0.6) {
  return classify_run(vf, 0, summary_for(vf, zeta, fr));
}

FlutterRun diverged(double vf) {
  return classify_run(vf, 3, {{"stopped", "diverged"}});
}

}  // namespace

// ---- the --vf list and the job plan ------------------------------------------------------------

TEST(FlutterVf, ParsesSortsAndNamesDirectories) {
  EXPECT_EQ(parse_vf_list("0.29, 0.25,0.27"), (std::vector<double>{0.25, 0.27, 0.29}));
  EXPECT_EQ(parse_vf_list("1e-1"), (std::vector<double>{0.1}));
  EXPECT_EQ(vf_dir_name(0.25), "vf_0.2500");
  EXPECT_EQ(vf_dir_name(1.23456), "vf_1.2346");
}

TEST(FlutterVf, BadListsAreOneLineErrorsNamingVf) {
  for (const char* bad : {"", " ", "0.25,", ",0.25", "0.25,,0.3", "abc", "0.25x", "0.25,abc", "0",
                          "-0.1", "0.25,0.25", "0.25,0.250001", "nan", "inf"}) {
    const std::string m = error_of([&] { parse_vf_list(bad); });
    EXPECT_TRUE(m.starts_with("--vf")) << bad << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_NE(error_of([] { parse_vf_list("0.25,0.25"); }).find("twice"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vf_list("0.3,-1"); }).find("not positive"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vf_list("0.3,x"); }).find("'x' is not a number"),
            std::string::npos);
}

TEST(FlutterJobs, PlanFollowsJobsThenOmpThenValues) {
  auto plan = [](int n, int cores, int jobs, int omp) {
    const JobPlan p = plan_jobs(n, cores, jobs, omp);
    return std::pair{p.jobs, p.threads};
  };
  EXPECT_EQ(plan(3, 16, 0, 0), (std::pair{3, 5}));    // one job per V_f
  EXPECT_EQ(plan(20, 16, 0, 0), (std::pair{16, 1}));  // up to the core count, 1 thread each
  EXPECT_EQ(plan(20, 16, 4, 0), (std::pair{4, 4}));   // --jobs
  EXPECT_EQ(plan(20, 16, 0, 8), (std::pair{2, 8}));   // OMP_NUM_THREADS per run
  EXPECT_EQ(plan(2, 16, 8, 0), (std::pair{2, 8}));    // never more jobs than values
  EXPECT_EQ(plan(3, 1, 0, 0), (std::pair{1, 1}));
  EXPECT_EQ(plan(5, 2, 0, 32), (std::pair{1, 2}));
}

// ---- classification and reuse ------------------------------------------------------------------

TEST(FlutterRuns, ClassifiesByExitCodeAndSummary) {
  const FlutterRun a = ok(0.25, 0.02, 0.7);
  EXPECT_EQ(a.status, RunStatus::Ok);
  EXPECT_TRUE(a.stable());
  EXPECT_DOUBLE_EQ(*a.damping, 0.02);
  EXPECT_DOUBLE_EQ(*a.freq_ratio, 0.7);
  EXPECT_EQ(a.dir, "vf_0.2500");
  EXPECT_EQ(classify_run(0.25, 2, summary_for(0.25, -0.01)).status, RunStatus::NotConverged);
  const FlutterRun d = diverged(0.3);
  EXPECT_EQ(d.status, RunStatus::Diverged);
  EXPECT_TRUE(d.usable());
  EXPECT_FALSE(d.stable());
  EXPECT_FALSE(d.damping);
  // A missing or non-finite damping, a summary of another V_f, no summary: failed.
  EXPECT_EQ(classify_run(0.25, 0, summary_for(0.25, std::nullopt)).status, RunStatus::Failed);
  EXPECT_EQ(classify_run(0.25, 0, summary_for(0.25, NAN)).status, RunStatus::Failed);
  EXPECT_EQ(classify_run(0.25, 0, summary_for(0.26, 0.01)).status, RunStatus::Failed);
  EXPECT_EQ(classify_run(0.25, 0, nullptr).status, RunStatus::Failed);
  EXPECT_EQ(classify_run(0.25, 0, json{{"converged", true}}).status, RunStatus::Failed);
  EXPECT_EQ(classify_run(0.25, 1, summary_for(0.25, 0.01)).status, RunStatus::Failed);
  EXPECT_EQ(classify_run(0.25, 130, summary_for(0.25, 0.01)).error, "stopped by SIGINT");
  EXPECT_EQ(classify_run(0.25, 128 + SIGKILL, nullptr).error, "killed by signal 9");
}

TEST(FlutterRuns, ReusesFinishedRunsRestartsStoppedOnes) {
  const json done = summary_for(0.25, 0.01);
  EXPECT_EQ(reuse_action(0.25, done, true, false), ReuseAction::Reuse);
  EXPECT_EQ(reuse_action(0.25, done, true, true), ReuseAction::Fresh);  // --rerun
  EXPECT_EQ(reuse_action(0.2500000001, done, false, false), ReuseAction::Reuse);
  EXPECT_EQ(reuse_action(0.2501, done, false, false), ReuseAction::Fresh);  // another V_f
  json nc = done;
  nc["converged"] = false;
  EXPECT_EQ(reuse_action(0.25, nc, false, false), ReuseAction::Reuse);
  EXPECT_EQ(reused_run(0.25, nc).status, RunStatus::NotConverged);
  EXPECT_TRUE(reused_run(0.25, nc).reused);
  json dv = summary_for(0.25, std::nullopt);
  dv["stopped"] = "diverged";
  EXPECT_EQ(reuse_action(0.25, dv, true, false), ReuseAction::Reuse);
  EXPECT_EQ(reused_run(0.25, dv).status, RunStatus::Diverged);
  // A diverged run's summary without aeroelastic.vf: the V_f the sweep recorded decides.
  const json bare = {{"converged", false}, {"stopped", "diverged"}};
  EXPECT_EQ(reuse_action(0.25, bare, true, false), ReuseAction::Fresh);
  EXPECT_EQ(reuse_action(0.25, bare, true, false, 0.25), ReuseAction::Reuse);
  EXPECT_EQ(reuse_action(0.25, bare, true, false, 0.26), ReuseAction::Fresh);
  json stopped = summary_for(0.25, 0.01);
  stopped["stopped"] = "SIGTERM";
  EXPECT_EQ(reuse_action(0.25, stopped, true, false), ReuseAction::Restart);
  EXPECT_EQ(reuse_action(0.25, stopped, false, false), ReuseAction::Fresh);
  EXPECT_EQ(reuse_action(0.25, nullptr, true, false), ReuseAction::Restart);  // killed
  EXPECT_EQ(reuse_action(0.25, nullptr, false, false), ReuseAction::Fresh);
  EXPECT_EQ(reuse_action(0.25, summary_for(0.25, std::nullopt), false, false), ReuseAction::Fresh);
}

// ---- the flutter point -------------------------------------------------------------------------

TEST(FlutterPointTest, CrossingBetweenTheRightPairLinearInDamping) {
  // ζ = 0.03, 0.01, -0.01, -0.03 at 0.25 .. 0.28: zero at 0.265; freq_ratio 0.70 → 0.60.
  const std::vector<FlutterRun> runs = {ok(0.28, -0.03, 0.55), ok(0.25, 0.03, 0.75),
                                        ok(0.27, -0.01, 0.6), ok(0.26, 0.01, 0.7)};
  const FlutterPoint p = find_flutter_point(runs);
  ASSERT_TRUE(p.vf);
  EXPECT_NEAR(*p.vf, 0.265, 1e-12);
  EXPECT_NEAR(*p.freq_ratio, 0.65, 1e-12);
  EXPECT_EQ(*p.bracket, (std::pair{0.26, 0.27}));
  EXPECT_TRUE(p.note.empty()) << p.note;
  // Unequal dampings: ζ = 0.03 at 0.26, -0.01 at 0.30 → 0.26 + 0.75 · 0.04 = 0.29.
  const FlutterPoint q = find_flutter_point({ok(0.26, 0.03), ok(0.30, -0.01)});
  EXPECT_NEAR(*q.vf, 0.29, 1e-12);
  // A run exactly at ζ = 0 is the flutter point.
  EXPECT_NEAR(*find_flutter_point({ok(0.2, 0.01), ok(0.3, 0.0)}).vf, 0.3, 1e-12);
}

TEST(FlutterPointTest, SeveralCrossingsTakeTheFirstFromTheStableSide) {
  // stable, unstable, stable again (a hump mode), unstable.
  const FlutterPoint p =
      find_flutter_point({ok(0.2, 0.02), ok(0.3, -0.02), ok(0.4, 0.02), ok(0.5, -0.02)});
  EXPECT_NEAR(*p.vf, 0.25, 1e-12);
  ASSERT_EQ(p.other_crossings.size(), 2u);
  EXPECT_NEAR(p.other_crossings[0], 0.35, 1e-12);
  EXPECT_NEAR(p.other_crossings[1], 0.45, 1e-12);
  EXPECT_NE(p.note.find("3 sign changes"), std::string::npos);
  // The lowest run already unstable: the first stable → unstable crossing, with a note.
  const FlutterPoint q = find_flutter_point({ok(0.2, -0.01), ok(0.3, 0.01), ok(0.4, -0.03)});
  EXPECT_NEAR(*q.vf, 0.325, 1e-12);
  EXPECT_NE(q.note.find("already unstable"), std::string::npos) << q.note;
  // Only unstable → stable: that crossing, said so.
  const FlutterPoint r = find_flutter_point({ok(0.2, -0.01), ok(0.3, 0.01)});
  EXPECT_NEAR(*r.vf, 0.25, 1e-12);
  EXPECT_NE(r.note.find("rises through zero"), std::string::npos);
}

TEST(FlutterPointTest, AGrowingComponentOfAnotherBranchIsNamed) {
  // Both runs stable by ξ1 (1.2 Hz); at 0.3 ξ3 carries a growing 4.6 Hz component (M = 1.141's
  // mode-3 branch at a fine step) and ξ2 a slightly growing one at the deciding frequency, which
  // is the same branch seen in another coordinate and is not reported.
  json a = summary_for(0.3, 0.02);
  a["aeroelastic"]["modes"] = json::array({{{"mode", 1}, {"zeta", 0.02}, {"freq_hz", 1.2}},
                                           {{"mode", 2}, {"zeta", -0.001}, {"freq_hz", 1.25}},
                                           {{"mode", 3},
                                            {"zeta", 0.02},
                                            {"freq_hz", 1.2},
                                            {"second", {{"zeta", -0.0009}, {"freq_hz", 4.6}}}}});
  const FlutterPoint p = find_flutter_point({ok(0.2, 0.03), classify_run(0.3, 0, a)});
  EXPECT_FALSE(p.vf);
  EXPECT_NE(p.note.find("all runs stable"), std::string::npos) << p.note;
  EXPECT_NE(p.note.find("at V_f = 0.3 the response of xi3 has a growing component at 4.6 Hz "
                        "(zeta = -0.0009)"),
            std::string::npos)
      << p.note;
  a["aeroelastic"]["modes"][2]["second"]["zeta"] = 0.001;  // damped: nothing to say
  EXPECT_EQ(find_flutter_point({ok(0.2, 0.03), classify_run(0.3, 0, a)}).note.find("xi"),
            std::string::npos);
}

TEST(FlutterPointTest, NoCrossingIsNullWithTheSide) {
  const FlutterPoint s = find_flutter_point({ok(0.2, 0.03), ok(0.3, 0.01)});
  EXPECT_FALSE(s.vf);
  EXPECT_FALSE(s.bracket);
  EXPECT_NE(s.note.find("all runs stable: the flutter point lies above V_f = 0.3"),
            std::string::npos)
      << s.note;
  const FlutterPoint u = find_flutter_point({ok(0.2, -0.01), diverged(0.3)});
  EXPECT_FALSE(u.vf);
  EXPECT_NE(u.note.find("all runs unstable: the flutter point lies below V_f = 0.2"),
            std::string::npos)
      << u.note;
  EXPECT_EQ(find_flutter_point({}).note, "no run gave a result");
  // Failed runs do not count.
  FlutterRun f = classify_run(0.25, 0, nullptr);
  EXPECT_FALSE(find_flutter_point({ok(0.2, 0.01), f}).vf);
}

TEST(FlutterPointTest, DivergedUnstableSideGivesABracket) {
  const FlutterPoint p = find_flutter_point({ok(0.2, 0.02), ok(0.25, 0.01), diverged(0.3)});
  EXPECT_FALSE(p.vf);
  ASSERT_TRUE(p.bracket);
  EXPECT_EQ(*p.bracket, (std::pair{0.25, 0.3}));
  EXPECT_NE(p.note.find("V_f = 0.3 diverged"), std::string::npos) << p.note;
  // A diverged run beyond the crossing is only recorded.
  const FlutterPoint q = find_flutter_point({ok(0.2, 0.02), ok(0.3, -0.02), diverged(0.4)});
  EXPECT_NEAR(*q.vf, 0.25, 1e-12);
  EXPECT_TRUE(q.other_crossings.empty());
}

TEST(FlutterSummary, HoldsThePointAndTheRunsSortedByVf) {
  std::vector<FlutterRun> runs = {diverged(0.3), ok(0.2, 0.02, 0.8), ok(0.25, -0.02, 0.6),
                                  classify_run(0.35, 1, nullptr)};
  const FlutterPoint p = find_flutter_point(runs);
  const json s = flutter_summary(runs, p);
  std::printf("%s\n%s", s.dump(1).c_str(), flutter_table(runs, p).c_str());
  EXPECT_NEAR(s["flutter_vf"].get<double>(), 0.225, 1e-12);
  EXPECT_NEAR(s["freq_ratio"].get<double>(), 0.7, 1e-12);
  EXPECT_EQ(s["mach"], 0.5);
  EXPECT_EQ(s["mass_ratio"], 60.0);
  ASSERT_EQ(s["runs"].size(), 4u);
  EXPECT_EQ(s["runs"][0]["vf"], 0.2);
  EXPECT_EQ(s["runs"][0]["stable"], true);
  EXPECT_EQ(s["runs"][0]["status"], "ok");
  EXPECT_EQ(s["runs"][0]["dir"], "vf_0.2000");
  EXPECT_EQ(s["runs"][1]["stable"], false);
  EXPECT_EQ(s["runs"][2]["status"], "diverged");
  EXPECT_TRUE(s["runs"][2]["damping"].is_null());
  EXPECT_EQ(s["runs"][2]["stable"], false);
  EXPECT_EQ(s["runs"][3]["status"], "failed");
  EXPECT_TRUE(s["runs"][3]["stable"].is_null());
  const json n = flutter_summary({ok(0.2, 0.01)}, find_flutter_point({ok(0.2, 0.01)}));
  EXPECT_TRUE(n["flutter_vf"].is_null());
  EXPECT_TRUE(n["freq_ratio"].is_null());
  EXPECT_NE(n["note"].get<std::string>().find("above"), std::string::npos);
}

TEST(FlutterChild, ParsesStepLinesAndErrorLines) {
  EXPECT_EQ(parse_step_line("step 3/40 t=0.1 xi1=0.2"), (std::pair{3, 40}));
  EXPECT_EQ(parse_step_line("step    12/400 t = 0.5"), (std::pair{12, 400}));
  EXPECT_EQ(parse_step_line("  step 40/40"), (std::pair{40, 40}));
  for (const char* no : {"steps 3/40", "step 3 /40", "step3/40", "step 3/0", "step a/40",
                         "step 3/40x", "  cycle 3 residual", "", "step "})
    EXPECT_FALSE(parse_step_line(no)) << no;
  EXPECT_EQ(child_error_line("stillgrid: case x\nstillgrid: error: flow.foo: unknown key\n\n"),
            "flow.foo: unknown key");
  EXPECT_EQ(child_error_line("something\nterminate called after throwing\n"),
            "terminate called after throwing");
  EXPECT_EQ(child_error_line(""), "");
}

// ---- the sweep, with a stand-in for `stillgrid run`
// ----------------------------------------------

namespace {

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// `stillgrid run CASE --set aeroelastic.vf=V ... (--output D | --restart D) [--steady-start S]`:
// ζ = 0.27 − V_f, ω/ω_α = 2 V_f; V_f ≥ 0.3 diverges; V_f = 0.2 has bad input; V_f = 0.21 writes
// no damping; the directory of --steady-start goes to `steady_start`. With --steady-only: a
// steady start, at once (FAKE_HOLD_STEADY: after writing `held`, at a signal;
// FAKE_STEADY_DIVERGES: exit 3; FAKE_STEADY_BAD: bad input, exit 1). FAKE_HOLD: after
// step 2 the run writes `held` and waits for a signal (SIGINT / SIGTERM then stop it as the real
// run does).
const char* kFakeRun = R"SH(#!/bin/sh
vf=""; out=""; restart=0; holder=""; steady=0; start=""
while [ $# -gt 0 ]; do
  case "$1" in
    --set) case "$2" in aeroelastic.vf=*) vf="${2#aeroelastic.vf=}";; esac; shift 2;;
    --output) out="$2"; shift 2;;
    --restart) out="$2"; restart=1; shift 2;;
    --steady-start) start="$2"; shift 2;;
    --steady-only) steady=1; shift;;
    *) shift;;
  esac
done
echo "$OMP_NUM_THREADS" > "$out/threads"
echo "restart=$restart" >> "$out/calls"
[ -n "$start" ] && echo "$start" > "$out/steady_start"
stop() {
  [ -n "$holder" ] && kill "$holder" 2>/dev/null
  : > "$out/checkpoint.bin"
  printf '{"converged": false, "stopped": "%s", "aeroelastic": {"vf": %s}}\n' "$1" "${vf:-null}" > "$out/summary.json"
  echo "stillgrid: stopped by $1" >&2
  exit "$2"
}
trap 'stop SIGINT 130' INT
trap 'stop SIGTERM 143' TERM
if [ "$steady" = 1 ]; then
  if [ -n "$FAKE_STEADY_BAD" ]; then
    echo "stillgrid: error: case.toml: the steady start's input is bad" >&2
    exit 1
  fi
  if [ -n "$FAKE_STEADY_DIVERGES" ]; then
    echo '{"converged": false, "stopped": "diverged"}' > "$out/summary.json"
    echo "stillgrid: solution diverged: block 1 cell (1, 2, 0)" >&2
    exit 3
  fi
  if [ -n "$FAKE_HOLD_STEADY" ]; then
    : > "$out/held"
    sleep 600 &
    holder=$!
    wait "$holder"
  fi
  echo '{"converged": true, "steady_only": true}' > "$out/summary.json"
  exit 0
fi
if [ "$vf" = "0.2" ]; then
  echo "stillgrid: error: aeroelastic.mass_ratio: must be positive" >&2
  exit 1
fi
echo "stillgrid: case fake"
echo "time,xi1" > "$out/history.csv"
i=1
while [ $i -le 10 ]; do
  echo "step $i/10 t=$i xi1=0.0"
  x=$(awk -v i="$i" -v v="$vf" 'BEGIN { print sin(i) * exp((v - 0.27) * 10 * i) }')
  echo "$i,$x" >> "$out/history.csv"
  if [ -n "$FAKE_HOLD" ] && [ $i -eq 2 ]; then
    : > "$out/held"
    sleep 600 &
    holder=$!
    wait "$holder"
  fi
  i=$((i + 1))
done
if awk -v v="$vf" 'BEGIN { exit !(v >= 0.3) }'; then
  echo '{"converged": false, "stopped": "diverged"}' > "$out/summary.json"
  echo "stillgrid: solution diverged: block 1 cell (1, 2, 0)" >&2
  exit 3
fi
if [ "$vf" = "0.21" ]; then
  printf '{"converged": true, "aeroelastic": {"vf": %s}}\n' "$vf" > "$out/summary.json"
  exit 0
fi
z=$(awk -v v="$vf" 'BEGIN { print 0.27 - v }')
fr=$(awk -v v="$vf" 'BEGIN { print 2 * v }')
printf '{"converged": true, "aeroelastic": {"vf": %s, "mach": 0.5, "mass_ratio": 60, "omega_alpha": 10, "damping": %s, "freq_hz": 1.5, "freq_ratio": %s, "modes": [{"mode": 1, "zeta": %s, "freq_hz": 1.5}]}}\n' "$vf" "$z" "$fr" "$z" > "$out/summary.json"
exit 0
)SH";

class FlutterSweep : public sg::testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    fake_ = path("fake_run.sh");
    std::ofstream(fake_) << kFakeRun;
    fs::permissions(fake_, fs::perms::owner_all);
  }
  pid_t start(const std::vector<std::string>& extra, const std::string& log, bool fake = true) {
    std::vector<std::string> args = {STILLGRID_EXE, "flutter", "cases/naca0012_steady"};
    if (fake) args.insert(args.end(), {"--executable", fake_, "-o", path("sweep")});
    args.insert(args.end(), extra.begin(), extra.end());
    const pid_t pid = fork();
    if (pid == 0) {
      const int out = open((log + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open((log + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, 1);
      dup2(err, 2);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    return pid;
  }
  static int wait(pid_t pid) {
    int st = 0;
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
  }
  int sweep(const std::vector<std::string>& extra, const std::string& log, bool fake = true) {
    return wait(start(extra, log, fake));
  }
  std::string out(const std::string& log) { return slurp(log + ".out"); }
  std::string err(const std::string& log) { return slurp(log + ".err"); }
  json summary() { return json::parse(slurp(path("sweep/summary.json"))); }
  std::string fake_;
};

bool python_with_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

}  // namespace

TEST_F(FlutterSweep, RunsInParallelFindsTheCrossingAndReusesRuns) {
  const std::string log = path("a");
  ASSERT_EQ(sweep({"--vf", "0.25,0.26,0.28,0.29,0.31", "--jobs", "2"}, log), 0) << err(log);
  std::printf("%s%s", out(log).c_str(), err(log).c_str());
  const json s = summary();
  EXPECT_NEAR(s["flutter_vf"].get<double>(), 0.27, 1e-9);
  EXPECT_NEAR(s["freq_ratio"].get<double>(), 0.54, 1e-9);
  EXPECT_EQ(s["mach"], 0.5);
  EXPECT_EQ(s["mass_ratio"], 60);
  EXPECT_EQ(s["complete"], true);
  ASSERT_EQ(s["runs"].size(), 5u);
  EXPECT_EQ(s["runs"][0]["dir"], "vf_0.2500");
  EXPECT_EQ(s["runs"][0]["stable"], true);
  EXPECT_EQ(s["runs"][2]["stable"], false);
  EXPECT_EQ(s["runs"][4]["status"], "diverged");
  EXPECT_TRUE(s["runs"][4]["damping"].is_null());
  // Progress: one line per 10% per run, the children's own lines not shown; the table.
  const std::string o = out(log);
  EXPECT_NE(o.find("V_f 0.2500: [####################] 100% step 10/10"), std::string::npos);
  EXPECT_NE(o.find("V_f 0.2800: [##########..........]  50% step 5/10"), std::string::npos);
  EXPECT_EQ(o.find("\nstep "), std::string::npos);
  EXPECT_EQ(o.find("stillgrid: case fake"), std::string::npos);
  EXPECT_NE(o.find("flutter: V_f = 0.2700"), std::string::npos);
  EXPECT_NE(slurp(path("sweep/vf_0.2500/stdout.log")).find("step 10/10"), std::string::npos);
  // OMP_NUM_THREADS = cores / jobs, the same for every run.
  const std::string threads = slurp(path("sweep/vf_0.2500/threads"));
  EXPECT_GE(std::stoi(threads), 1);
  EXPECT_EQ(slurp(path("sweep/vf_0.3100/threads")), threads);
  // One steady start, with the threads of both slots, which every run started from.
  EXPECT_EQ(slurp(path("sweep/steady/calls")), "restart=0\n");
  EXPECT_EQ(std::stoi(slurp(path("sweep/steady/threads"))), 2 * std::stoi(threads));
  EXPECT_EQ(slurp(path("sweep/vf_0.2900/steady_start")), path("sweep/steady") + "\n");
  if (python_with_matplotlib()) {
    EXPECT_TRUE(fs::exists(path("sweep/flutter.png"))) << err(log);
  }

  // The same command again: every run reused; --rerun runs them again.
  ASSERT_EQ(sweep({"--vf", "0.25,0.26,0.28,0.29,0.31", "--jobs", "2"}, log), 0) << err(log);
  EXPECT_NE(out(log).find("0 to run"), std::string::npos) << out(log);
  EXPECT_NE(out(log).find("V_f 0.3100: reused: diverged"), std::string::npos) << out(log);
  EXPECT_EQ(slurp(path("sweep/vf_0.2500/calls")), "restart=0\n");
  EXPECT_NEAR(summary()["flutter_vf"].get<double>(), 0.27, 1e-9);
  // Other overrides, or another build of the solver: the runs are not reused, nor their start.
  ASSERT_EQ(sweep({"--vf", "0.25", "--set", "solver.cfl=4"}, log), 0) << err(log);
  EXPECT_NE(out(log).find("1 to run"), std::string::npos) << out(log);
  EXPECT_EQ(slurp(path("sweep/vf_0.2500/calls")), "restart=0\nrestart=0\n");
  EXPECT_EQ(slurp(path("sweep/steady/calls")), "restart=0\nrestart=0\n");
  fs::last_write_time(fake_, fs::last_write_time(fake_) + std::chrono::seconds(5));
  ASSERT_EQ(sweep({"--vf", "0.25", "--set", "solver.cfl=4"}, log), 0) << err(log);
  EXPECT_EQ(slurp(path("sweep/vf_0.2500/calls")), "restart=0\nrestart=0\nrestart=0\n");
  ASSERT_EQ(sweep({"--vf", "0.25,0.3", "--rerun"}, log), 0) << err(log);
  EXPECT_EQ(slurp(path("sweep/vf_0.2500/calls")), "restart=0\nrestart=0\nrestart=0\nrestart=0\n");
  const json t = summary();
  EXPECT_EQ(t["runs"].size(), 2u);
  EXPECT_EQ(t["runs"][0]["reused"], false);
  EXPECT_TRUE(t["flutter_vf"].is_null());  // 0.25 stable, 0.3 diverged: a bracket only
  EXPECT_EQ(t["bracket"], json({0.25, 0.3}));
}

TEST_F(FlutterSweep, NoCrossingAndAFailedRun) {
  const std::string log = path("b");
  EXPECT_EQ(sweep({"--vf", "0.21,0.22,0.23"}, log), 2) << err(log);
  const json s = summary();
  EXPECT_TRUE(s["flutter_vf"].is_null());
  EXPECT_NE(s["note"].get<std::string>().find("above V_f = 0.23"), std::string::npos);
  EXPECT_EQ(s["runs"][0]["status"], "failed");
  EXPECT_NE(s["runs"][0]["error"].get<std::string>().find("damping"), std::string::npos);
  EXPECT_NE(err(log).find("some runs failed"), std::string::npos);
}

TEST_F(FlutterSweep, AChildWithBadInputAbortsTheSweepWithItsErrorLine) {
  const std::string log = path("c");
  EXPECT_EQ(sweep({"--vf", "0.2,0.25", "--jobs", "1"}, log), 1);
  std::printf("%s", err(log).c_str());
  EXPECT_EQ(err(log), "stillgrid: error: run V_f = 0.2 (" + path("sweep") +
                          "/vf_0.2000): aeroelastic.mass_ratio: must be positive\n");
  EXPECT_FALSE(fs::exists(path("sweep/vf_0.2500/calls")));  // not started after the failure
}

TEST_F(FlutterSweep, SigintStopsTheRunsAndTheSameCommandResumes) {
  const std::string log = path("d");
  setenv("FAKE_HOLD", "1", 1);
  const pid_t pid = start({"--vf", "0.25,0.29"}, log);
  // Both runs are under way, holding after step 2 until the signal comes (a minute at most,
  // so that a run that never gets there fails the test instead of hanging it).
  for (int k = 0; k < 12000 && !(fs::exists(path("sweep/vf_0.2500/held")) &&
                                 fs::exists(path("sweep/vf_0.2900/held")));
       ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(path("sweep/vf_0.2500/held")) && fs::exists(path("sweep/vf_0.2900/held")))
      << err(log);
  kill(pid, SIGINT);
  EXPECT_EQ(wait(pid), 130) << err(log);
  unsetenv("FAKE_HOLD");
  std::printf("%s", err(log).c_str());
  EXPECT_NE(err(log).find("stillgrid: flutter sweep stopped by SIGINT: 0 of 2 runs finished"),
            std::string::npos);
  EXPECT_NE(err(log).find("resume with the same command"), std::string::npos);
  const json s = summary();
  EXPECT_EQ(s["complete"], false);
  EXPECT_EQ(s["stopped"], "SIGINT");
  EXPECT_EQ(s["runs"][0]["error"], "stopped by SIGINT");
  EXPECT_NE(slurp(path("sweep/vf_0.2500/stderr.log")).find("stopped by SIGINT"), std::string::npos);
  // Resumed: both restarted from their checkpoints.
  ASSERT_EQ(sweep({"--vf", "0.25,0.29"}, log), 0) << err(log);
  EXPECT_EQ(slurp(path("sweep/vf_0.2500/calls")), "restart=0\nrestart=1\n");
  EXPECT_NEAR(summary()["flutter_vf"].get<double>(), 0.27, 1e-9);
}

TEST_F(FlutterSweep, ASteadyStartStoppedBySigintIsRestartedFromItsCheckpoint) {
  const std::string log = path("h");
  setenv("FAKE_HOLD_STEADY", "1", 1);
  const pid_t pid = start({"--vf", "0.25,0.29"}, log);
  for (int k = 0; k < 12000 && !fs::exists(path("sweep/steady/held")); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(path("sweep/steady/held"))) << err(log);
  kill(pid, SIGINT);
  EXPECT_EQ(wait(pid), 130) << err(log);
  unsetenv("FAKE_HOLD_STEADY");
  EXPECT_FALSE(fs::exists(path("sweep/vf_0.2500/calls")));  // no run started before it
  ASSERT_EQ(sweep({"--vf", "0.25,0.29"}, log), 0) << err(log);
  EXPECT_EQ(slurp(path("sweep/steady/calls")), "restart=0\nrestart=1\n");
  EXPECT_EQ(slurp(path("sweep/vf_0.2500/steady_start")), path("sweep/steady") + "\n");
  EXPECT_NEAR(summary()["flutter_vf"].get<double>(), 0.27, 1e-9);
}

TEST_F(FlutterSweep, ADivergedSteadyStartLeavesEachRunToComputeItsOwn) {
  // As before the shared start: the runs then diverge or not on their own and are classified.
  const std::string log = path("k");
  setenv("FAKE_STEADY_DIVERGES", "1", 1);
  const int code = sweep({"--vf", "0.25,0.29"}, log);
  unsetenv("FAKE_STEADY_DIVERGES");
  ASSERT_EQ(code, 0) << err(log);
  EXPECT_FALSE(fs::exists(path("sweep/vf_0.2500/steady_start")));
  EXPECT_EQ(slurp(path("sweep/vf_0.2500/calls")), "restart=0\n");
  EXPECT_NEAR(summary()["flutter_vf"].get<double>(), 0.27, 1e-9);
}

TEST_F(FlutterSweep, ASteadyStartWithBadInputAbortsTheSweepWithItsErrorLine) {
  const std::string log = path("l");
  setenv("FAKE_STEADY_BAD", "1", 1);
  const int code = sweep({"--vf", "0.25"}, log);
  unsetenv("FAKE_STEADY_BAD");
  EXPECT_EQ(code, 1);
  const std::string e = err(log);
  EXPECT_EQ(e, "stillgrid: error: the steady start (" + path("sweep") +
                   "/steady) ended with exit code 1: case.toml: the steady start's input is bad\n");
  EXPECT_FALSE(fs::exists(path("sweep/vf_0.2500/stderr.log")));  // not started after it
}

// ---- the real executable -----------------------------------------------------------------------

TEST_F(FlutterSweep, AnUnknownKeyAbortsTheSweepBeforeAnyRun) {
  const std::string log = path("e");
  EXPECT_EQ(sweep({"--vf", "0.25", "-o", path("real"), "--set", "flow.no_such_key=1"}, log, false),
            1);
  const std::string e = err(log);
  std::printf("%s", e.c_str());
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  // The sweep reads the case (its settings are the runs' identity) before it starts any run.
  EXPECT_TRUE(e.starts_with("stillgrid: error: ")) << e;
  EXPECT_NE(e.find("unknown key 'flow.no_such_key'"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(path("real/steady/stderr.log")));
  EXPECT_FALSE(fs::exists(path("real/vf_0.2500/stderr.log")));
}

TEST_F(FlutterSweep, BadVfListIsOneLineNamingVf) {
  for (const std::string vf : {"", "0.25,abc", "0.25,0.25", "-1"}) {
    const std::string log = path("f");
    EXPECT_EQ(sweep({"--vf", vf}, log), 1) << vf;
    const std::string e = err(log);
    EXPECT_TRUE(e.starts_with("stillgrid: error: --vf")) << e;
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    EXPECT_FALSE(fs::exists(path("sweep/vf_0.2500"))) << vf;
  }
  const std::string log = path("g");
  EXPECT_EQ(sweep({"--vf", "0.25", "--set", "aeroelastic.vf=0.3"}, log), 1);
  EXPECT_NE(err(log).find("give the values with --vf"), std::string::npos);
}
