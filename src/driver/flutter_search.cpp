#include "driver/flutter_search.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"

namespace sg::driver {

namespace {

// Rounds to 4 decimals; drops values outside [lo, hi], those already run (same directory name)
// and duplicates.
std::vector<double> fresh(std::vector<double> v, const std::vector<FlutterRun>& runs, double lo,
                          double hi) {
  std::set<std::string> seen;
  for (const auto& r : runs) seen.insert(vf_dir_name(r.vf));
  std::vector<double> out;
  std::sort(v.begin(), v.end());
  for (double x : v) {
    x = std::clamp(std::round(x * 1e4) * 1e-4, lo, hi);  // as the run directories name them
    if (seen.insert(vf_dir_name(x)).second) out.push_back(x);
  }
  return out;
}

// The zero of the line through (a, za) and (b, zb).
double secant_zero(double a, double za, double b, double zb) {
  return a - za * (b - a) / (zb - za);
}

}  // namespace

void check_search_options(const SearchOptions& o) {
  if (!(o.lo > 0 && o.hi > o.lo)) input_error("--range {},{}: expected 0 < low < high", o.lo, o.hi);
  if (!(o.start >= o.lo && o.start <= o.hi))
    input_error("--start {}: expected a V_f within --range {},{}", o.start, o.lo, o.hi);
  if (!(o.tol > 0 && o.tol < 0.5)) input_error("--tol {}: expected 0 < tol < 0.5", o.tol);
  if (o.max_runs < 2) input_error("--max-runs {}: expected at least 2", o.max_runs);
}

SearchStep next_search_step(const std::vector<FlutterRun>& all, const SearchOptions& o) {
  std::vector<FlutterRun> runs;
  for (const auto& r : all)
    if (r.usable()) runs.push_back(r);
  std::sort(runs.begin(), runs.end(),
            [](const FlutterRun& a, const FlutterRun& b) { return a.vf < b.vf; });
  const int n = std::max(1, o.per_round);
  SearchStep s;
  auto run = [&](std::vector<double> v) {
    s.kind = SearchStep::Kind::Run;
    s.next = fresh(std::move(v), all, o.lo, o.hi);
    return s;
  };
  auto stop = [&](SearchStep::Kind kind, std::string msg) {
    s.kind = kind;
    s.next.clear();
    s.message = std::move(msg);
    return s;
  };
  if (runs.empty()) {
    if (int(all.size()) >= o.max_runs)
      return stop(SearchStep::Kind::NoBracket, "no run gave a result within the run limit");
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(o.start * std::pow(1 + o.step, i));
    return run(v);
  }
  const bool run_limit = int(all.size()) >= o.max_runs;
  const FlutterRun &low = runs.front(), &high = runs.back();
  // Beyond an end (dir +1: above the highest run, −1: below the lowest): around the secant
  // extrapolation of the two end dampings (points 3 % either side of it) where that lies within
  // the step limit, else geometric steps of that limit (twice the gap to the neighbouring run,
  // at least `step`, at most 50 %).
  auto extend = [&](int dir) {
    const FlutterRun& e = dir > 0 ? high : low;
    double h = o.step;
    std::vector<double> v;
    if (runs.size() >= 2) {
      const FlutterRun& f = dir > 0 ? runs[runs.size() - 2] : runs[1];
      h = std::min(0.5, std::max(o.step, 2 * std::abs(std::log(e.vf / f.vf))));
      if (e.damping && f.damping && *e.damping != *f.damping) {
        const double z = secant_zero(f.vf, *f.damping, e.vf, *e.damping);
        const double hz = z > 0 ? dir * std::log(z / e.vf) : -1;
        if (hz > 0 && hz <= h) {
          for (int i = 0; i < n; ++i) {
            const double x = z * (1 + 0.03 * (2 * i - (n - 1)));
            v.push_back(dir > 0 ? std::max(x, e.vf * (1 + 2 * o.tol))
                                : std::min(x, e.vf * (1 - 2 * o.tol)));
          }
          return v;
        }
      }
    }
    double x = e.vf;
    for (int i = 0; i < n; ++i) {
      x = dir > 0 ? x * std::exp(h) : x / std::exp(h);
      v.push_back(x);
    }
    return v;
  };
  if (!low.stable()) {
    // Unstable at the lowest V_f run: a crossing may lie below.
    if (low.vf <= o.lo * (1 + 1e-9))
      return stop(SearchStep::Kind::NoBracket,
                  fmt::format("unstable already at the low end of the range, V_f = {:.4f}: the "
                              "flutter point lies below it (lower --range)",
                              low.vf));
    if (run_limit)
      return stop(SearchStep::Kind::NoBracket,
                  fmt::format("run limit ({} runs) reached; every run unstable down to V_f = "
                              "{:.4f}",
                              o.max_runs, low.vf));
    return run(extend(-1));
  }
  // The lowest destabilising crossing: the first unstable run above a stable one.
  std::size_t k = 0;
  while (k + 1 < runs.size() && runs[k + 1].stable()) ++k;
  if (k + 1 == runs.size()) {
    if (high.vf >= o.hi * (1 - 1e-9))
      return stop(SearchStep::Kind::NoBracket,
                  fmt::format("stable up to the high end of the range, V_f = {:.4f}: no flutter "
                              "point within it (raise --range)",
                              high.vf));
    if (run_limit)
      return stop(SearchStep::Kind::NoBracket,
                  fmt::format("run limit ({} runs) reached; every run stable up to V_f = {:.4f}",
                              o.max_runs, high.vf));
    return run(extend(+1));
  }
  const FlutterRun &a = runs[k], &b = runs[k + 1];
  const double za = *a.damping;
  // The estimate, its uncertainty and the V_f the identification scatter spans.
  double v = 0.5 * (a.vf + b.vf), slope = 0;
  if (b.damping) {
    v = secant_zero(a.vf, za, b.vf, *b.damping);
    slope = (*b.damping - za) / (b.vf - a.vf);
  }
  const double u = std::max(v - a.vf, b.vf - v);
  const double sigma = std::max(a.damping_scatter.value_or(0), b.damping_scatter.value_or(0));
  const double u_scatter = slope != 0 ? sigma / std::abs(slope) : 0;
  const double goal = std::max(o.tol * v, u_scatter);
  if (u <= goal || run_limit) {
    s.kind = SearchStep::Kind::Done;
    s.point = find_flutter_point(all);
    if (!b.damping) {
      s.point.vf = v;  // the unstable end diverged: the middle of the bracket
      s.point.freq_ratio = a.freq_ratio;
    }
    s.uncertainty = u;
    s.limited_by = u > goal                ? "run limit"
                   : u_scatter > o.tol * v ? "identification scatter"
                                           : "tolerance";
    s.message = fmt::format(
        "V_f = {:.4f} +- {:.4f} ({:.2f} %), between the runs at {:.4f} and {:.4f}; limited by the "
        "{}{}",
        v, u, 100 * u / v, a.vf, b.vf, s.limited_by,
        s.limited_by == "identification scatter"
            ? fmt::format(" (+-{:.5f} in zeta, larger than +-{:.1f} % in V_f)", sigma, 100 * o.tol)
        : s.limited_by == "run limit" ? fmt::format(" ({} runs)", o.max_runs)
                                      : fmt::format(" (+-{:.1f} %)", 100 * o.tol));
    return s;
  }
  std::vector<double> next;
  if (!b.damping) {
    for (int i = 1; i <= n; ++i) next.push_back(a.vf + (b.vf - a.vf) * i / (n + 1));
  } else if (n >= 2) {
    const double t = 0.9 * o.tol;
    for (double x : {v * (1 - t), v * (1 + t)})
      if (x > a.vf && x < b.vf) next.push_back(x);
    for (int i = 1; int(next.size()) < n; ++i)  // more runs per round: spread over the bracket
      next.push_back(a.vf + (b.vf - a.vf) * i / (n - 1));
  } else {
    double x = v;
    if (v - a.vf < o.tol * v) x = std::min(a.vf * (1 + 2 * o.tol), 0.5 * (v + b.vf));
    if (b.vf - v < o.tol * v) x = std::max(b.vf * (1 - 2 * o.tol), 0.5 * (v + a.vf));
    next.push_back(x);
  }
  auto inside = [&](std::vector<double> v) {
    std::erase_if(v, [&](double x) { return x <= a.vf || x >= b.vf; });
    s = run(v);
    std::erase_if(s.next, [&](double x) { return x <= a.vf || x >= b.vf; });  // after rounding
  };
  inside(next);
  if (s.next.empty()) {
    // The estimate sits on an end (to the 4 decimals of the runs): split the bracket instead.
    std::vector<double> split;
    for (int i = 1; i <= n; ++i) split.push_back(a.vf + (b.vf - a.vf) * i / (n + 1));
    inside(split);
  }
  if (s.next.empty()) {
    // Every candidate was run already (same 4 decimals): the bracket is as narrow as the run
    // directories allow.
    s.kind = SearchStep::Kind::Done;
    s.point = find_flutter_point(all);
    s.uncertainty = u;
    s.limited_by = "tolerance";
    s.message = fmt::format(
        "V_f = {:.4f} +- {:.4f}: the bracket [{:.4f}, {:.4f}] is as narrow "
        "as the V_f resolution of the runs (1e-4)",
        v, u, a.vf, b.vf);
  }
  return s;
}

}  // namespace sg::driver
