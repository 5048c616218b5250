// The automatic flutter search (driver/flutter_search.hpp) on synthetic damping curves ζ(V_f) whose
// zeros are known: the search is driven round by round as `stillgrid flutter` drives it, each
// "run" evaluating the curve. It must find the zero to its tolerance with few runs, take the
// lowest of several crossings and report the others, say when the identification scatter limits
// it, approach a diverged unstable side, and refuse to extrapolate when the range has no sign
// change.
#include "driver/flutter_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "../support/scratch.hpp"

namespace {

using namespace sg::driver;
using Curve = std::function<double(double)>;

FlutterRun eval(double vf, const Curve& zeta, double scatter = 0, bool diverge_unstable = false) {
  FlutterRun r;
  r.vf = vf;
  r.dir = vf_dir_name(vf);
  const double z = zeta(vf);
  if (diverge_unstable && z < 0) {
    r.status = RunStatus::Diverged;
    return r;
  }
  r.status = RunStatus::Ok;
  r.damping = z;
  r.freq_ratio = 0.3 + 0.2 * vf;  // linear in V_f: the interpolated ratio is known too
  if (scatter > 0) r.damping_scatter = scatter;
  return r;
}

struct Search {
  SearchStep last;
  std::vector<FlutterRun> runs;
  int rounds = 0;
};

Search drive(const Curve& zeta, SearchOptions o, std::vector<FlutterRun> runs = {},
             double scatter = 0, bool diverge = false) {
  Search s;
  s.runs = std::move(runs);
  for (s.rounds = 0; s.rounds < 40; ++s.rounds) {
    s.last = next_search_step(s.runs, o);
    if (s.last.kind != SearchStep::Kind::Run) return s;
    EXPECT_FALSE(s.last.next.empty());
    EXPECT_LE(int(s.last.next.size()), o.per_round);
    for (double v : s.last.next) {
      EXPECT_GE(v, o.lo);
      EXPECT_LE(v, o.hi);
      s.runs.push_back(eval(v, zeta, scatter, diverge));
    }
  }
  ADD_FAILURE() << "the search did not end in 40 rounds";
  return s;
}

// A smooth, curved damping with its zero at 0.3123.
const Curve kOneZero = [](double v) { return 0.1 * (0.3123 - v) * (1 + 3 * v); };

}  // namespace

TEST(FlutterSearch, FindsAKnownZeroToTheToleranceWithTwoRunsPerRound) {
  SearchOptions o;
  o.start = 0.22;
  const Search s = drive(kOneZero, o);
  ASSERT_EQ(s.last.kind, SearchStep::Kind::Done) << s.last.message;
  ASSERT_TRUE(s.last.point.vf);
  EXPECT_EQ(s.last.limited_by, "tolerance");
  EXPECT_LE(s.last.uncertainty, 0.005 * *s.last.point.vf);
  EXPECT_NEAR(*s.last.point.vf, 0.3123, s.last.uncertainty);
  EXPECT_NEAR(*s.last.point.vf, 0.3123, 0.0003);  // linear interpolation in a 1 % bracket
  ASSERT_TRUE(s.last.point.freq_ratio);
  EXPECT_NEAR(*s.last.point.freq_ratio, 0.3 + 0.2 * 0.3123, 1e-4);
  // The bracket holds the true zero.
  ASSERT_TRUE(s.last.point.bracket);
  EXPECT_LT(s.last.point.bracket->first, 0.3123);
  EXPECT_GT(s.last.point.bracket->second, 0.3123);
  std::printf("%zu runs in %d rounds: %s\n", s.runs.size(), s.rounds, s.last.message.c_str());
  EXPECT_LE(s.runs.size(), 10u);
}

TEST(FlutterSearch, FindsTheZeroWithOneRunPerRoundAndFromAboveIt) {
  for (double start : {0.2, 0.45}) {
    SearchOptions o;
    o.start = start;
    o.per_round = 1;
    const Search s = drive(kOneZero, o);
    ASSERT_EQ(s.last.kind, SearchStep::Kind::Done) << start << ": " << s.last.message;
    EXPECT_LE(s.last.uncertainty, 0.005 * *s.last.point.vf);
    EXPECT_NEAR(*s.last.point.vf, 0.3123, s.last.uncertainty) << start;
    std::printf("start %.2f: %zu runs: %s\n", start, s.runs.size(), s.last.message.c_str());
    EXPECT_LE(s.runs.size(), 10u) << start;
  }
}

TEST(FlutterSearch, TheLowestOfSeveralCrossingsIsTheFlutterPointAndTheOthersAreReported) {
  // A hump mode: unstable between 0.3292 and 0.3808, stable again, then the main branch crosses
  // at 0.45. An earlier coarse sweep in the same directory saw all three sign changes.
  const Curve two = [](double v) {
    return std::min(0.3 * (v - 0.355) * (v - 0.355) - 0.0002, 0.1 * (0.45 - v));
  };
  std::vector<FlutterRun> sweep;
  for (double v : {0.25, 0.30, 0.35, 0.40, 0.48}) sweep.push_back(eval(v, two));
  ASSERT_LT(*sweep[2].damping, 0);
  ASSERT_GT(*sweep[3].damping, 0);
  SearchOptions o;
  o.start = 0.25;
  const Search s = drive(two, o, sweep);
  ASSERT_EQ(s.last.kind, SearchStep::Kind::Done) << s.last.message;
  EXPECT_NEAR(*s.last.point.vf, 0.355 - std::sqrt(0.0002 / 0.3), s.last.uncertainty);
  ASSERT_EQ(s.last.point.other_crossings.size(), 2u);
  // Not refined: interpolated between the sweep's runs around them.
  EXPECT_GT(s.last.point.other_crossings[0], 0.35);  // restabilising at 0.3808
  EXPECT_LT(s.last.point.other_crossings[0], 0.40);
  EXPECT_GT(s.last.point.other_crossings[1], 0.40);  // the main branch at 0.45
  EXPECT_LT(s.last.point.other_crossings[1], 0.48);
  // And from a start below the hump with no earlier runs, the hump's crossing, not the main one.
  const Search fresh = drive(two, o);
  ASSERT_EQ(fresh.last.kind, SearchStep::Kind::Done) << fresh.last.message;
  EXPECT_NEAR(*fresh.last.point.vf, 0.3292, 0.002) << fresh.last.message;
}

TEST(FlutterSearch, NoSignChangeInTheRangeIsAClearMessageNotAnExtrapolation) {
  SearchOptions o;
  o.start = 0.3;
  o.hi = 0.6;
  const Search up = drive([](double v) { return 0.02 - 0.01 * v; }, o);  // zero at 2.0
  ASSERT_EQ(up.last.kind, SearchStep::Kind::NoBracket);
  EXPECT_NE(up.last.message.find("stable up to the high end of the range, V_f = 0.6000"),
            std::string::npos)
      << up.last.message;
  EXPECT_FALSE(up.last.point.vf);
  EXPECT_LE(up.runs.size(), 12u);
  const Search down = drive([](double v) { return -0.01 - v; }, o);
  ASSERT_EQ(down.last.kind, SearchStep::Kind::NoBracket);
  EXPECT_NE(down.last.message.find("unstable already at the low end of the range, V_f = 0.1000"),
            std::string::npos)
      << down.last.message;
  // The run limit ends a search that would go on.
  o.hi = 1.0;
  o.max_runs = 4;
  const Search limited = drive([](double v) { return 0.02 - 0.01 * v; }, o);
  ASSERT_EQ(limited.last.kind, SearchStep::Kind::NoBracket);
  EXPECT_NE(limited.last.message.find("run limit"), std::string::npos) << limited.last.message;
  EXPECT_LE(limited.runs.size(), 5u);
}

TEST(FlutterSearch, StopsAtTheScatterOfTheIdentificationWhenThatIsLarger) {
  // σ_ζ = 0.002 on a slope of about 0.19 per unit V_f: ±0.011 in V_f, 3.4 %.
  SearchOptions o;
  o.start = 0.22;
  const Search s = drive(kOneZero, o, {}, 0.002);
  ASSERT_EQ(s.last.kind, SearchStep::Kind::Done) << s.last.message;
  EXPECT_EQ(s.last.limited_by, "identification scatter") << s.last.message;
  EXPECT_GT(s.last.uncertainty, 0.005 * *s.last.point.vf);
  EXPECT_NEAR(*s.last.point.vf, 0.3123, s.last.uncertainty);
  const Search precise = drive(kOneZero, o, {}, 1e-6);
  EXPECT_EQ(precise.last.limited_by, "tolerance");
  EXPECT_LT(s.runs.size(), precise.runs.size());
}

TEST(FlutterSearch, ADivergedUnstableSideIsApproachedByTrisection) {
  SearchOptions o;
  o.start = 0.26;
  const Search s = drive(kOneZero, o, {}, 0, true);
  ASSERT_EQ(s.last.kind, SearchStep::Kind::Done) << s.last.message;
  EXPECT_NEAR(*s.last.point.vf, 0.3123, s.last.uncertainty);
  EXPECT_LE(s.last.uncertainty, 0.005 * *s.last.point.vf);
}

TEST(FlutterSearch, BadOptionsNameTheOption) {
  SearchOptions o;
  o.lo = 0.5;
  o.hi = 0.4;
  EXPECT_NE(sg::testing::error_of([&] { check_search_options(o); }).find("--range"),
            std::string::npos);
  o = {};
  o.start = 2;
  EXPECT_NE(sg::testing::error_of([&] { check_search_options(o); }).find("--start"),
            std::string::npos);
}
