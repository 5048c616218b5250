#include "driver/boundary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "driver/sweep.hpp"
#include "io/conditions.hpp"
#include "io/config.hpp"
#include "io/files.hpp"
#include "unsteady/wall_model.hpp"

namespace sg::driver {

namespace {

nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string cell(const std::optional<double>& v) {
  return v ? fmt::format("{:.4f}", *v) : std::string();
}

// "both" (the paper's pair), or a comma-separated list of wall methods (their case-file names),
// each once.
std::vector<std::string> method_list(const std::string& m) {
  if (m == "both") return {"transpiration", "moving-grid"};
  std::vector<std::string> out;
  for (const std::string& one : comma_list(m)) {
    bool known = false;
    for (WallMethod w :
         {WallMethod::Transpiration, WallMethod::Transpiration2, WallMethod::MovingGrid})
      known = known || one == wall_method_name(w);
    if (!known)
      input_error(
          "--methods {}: '{}' is not a wall method; expected both, or a comma-separated list of "
          "transpiration, transpiration2 and moving-grid",
          m, one);
    if (std::find(out.begin(), out.end(), one) != out.end())
      input_error("--methods {}: '{}' is given twice", m, one);
    out.push_back(one);
  }
  return out;
}

const FlutterCondition* row_at(const std::vector<FlutterCondition>& t, double mach) {
  for (const auto& c : t)
    if (std::abs(c.mach - mach) <= 5e-4) return &c;
  return nullptr;
}

}  // namespace

double boundary_start(double, std::optional<double> measured, std::optional<double> previous,
                      std::optional<double> linear, double fallback) {
  if (measured) return 0.95 * *measured;
  if (previous) return *previous;
  if (linear) return 0.95 * *linear;
  return fallback;
}

std::optional<double> boundary_eta(const std::vector<BoundaryPoint>& points, int parallel) {
  std::map<std::string, std::pair<double, int>> rate;  // method: seconds, runs
  int found = 0, found_runs = 0;
  for (const auto& p : points) {
    auto& r = rate[p.method];
    r.first += p.seconds;
    r.second += p.runs_done;
    if (p.result == "found") {
      ++found;
      found_runs += p.runs;
    }
  }
  auto per_run = [&](const std::string& m) -> std::optional<double> {
    const auto& r = rate[m];
    if (r.second > 0) return r.first / r.second;
    // A method not yet timed from another that is: a moving-grid run costs about twice a
    // stationary-grid one (either order of wall).
    auto cost = [](const std::string& me) { return me == "moving-grid" ? 2.0 : 1.0; };
    for (const auto& [other, o] : rate)
      if (o.second > 0) return o.first / o.second * cost(m) / cost(other);
    return std::nullopt;
  };
  const double runs_per_point = found > 0 ? double(found_runs) / found : 6.0;
  double left = 0;
  for (const auto& p : points) {
    if (p.result != "pending" && p.result != "incomplete") continue;
    const auto s = per_run(p.method);
    if (!s) return std::nullopt;
    left += std::max(0.0, runs_per_point - p.runs) * *s;
  }
  return left / std::max(1, parallel);
}

ConditionsStudy read_conditions_study(const std::string& case_path,
                                      const std::vector<std::string>& overrides,
                                      const std::string& linear, const std::string& machs,
                                      const std::string& what) {
  ConditionsStudy s{load_case(case_path, overrides), {}, {}, {}};
  const AeroelasticConfig& a = s.c.aeroelastic;
  if (!a.enabled || a.conditions.empty())
    input_error(
        "{}: {} needs an aeroelastic case with aeroelastic.conditions (a table of Mach "
        "numbers and mass ratios)",
        s.c.file, what);
  s.table = read_flutter_conditions(resolve_case_path(a.conditions, s.c.file));
  if (!linear.empty()) s.linear = read_flutter_conditions(resolve_case_path(linear, ""), false);
  if (machs.empty())
    for (const auto& r : s.table) s.machs.push_back(r.mach);
  else
    for (double m : parse_vf_list(machs))
      s.machs.push_back(find_condition(s.table, m, a.conditions, "--machs").mach);
  return s;
}

int run_boundary(const BoundaryOptions& o) {
  const FlutterOptions& f = o.flutter;
  if (f.jobs < 0) input_error("--jobs {}: expected a positive number of parallel runs", f.jobs);
  for (const auto& s : f.overrides) {
    const std::string key = s.substr(0, s.find('='));
    for (const char* own : {"aeroelastic.vf", "aeroelastic.condition", "wall.method", "flow.mach",
                            "aeroelastic.mass_ratio"})
      if (key == own)
        input_error("--set {}: the boundary sets {} for each point (use --machs, --methods)", s,
                    own);
  }
  const std::vector<std::string> methods = method_list(o.methods);
  const ConditionsStudy study =
      read_conditions_study(f.case_path, f.overrides, o.linear, o.machs, "the boundary");
  const CaseConfig& c = study.c;
  const std::vector<FlutterCondition>& table = study.table;
  const std::vector<FlutterCondition>& linear = study.linear;
  const std::vector<double>& machs = study.machs;
  const std::string dir =
      f.output.empty() ? "results/boundary_" + case_stem(f.case_path) : f.output;
  prepare_output_dir(dir);
  SearchOptions so = search_options(f);
  so.per_round =
      f.jobs > 0 ? f.jobs : std::max(1, available_cores() / std::max(1, omp_threads_env()));

  std::vector<BoundaryPoint> points;
  for (double m : machs)
    for (const auto& me : methods) {
      BoundaryPoint p;
      p.mach = m;
      p.method = me;
      points.push_back(p);
    }

  auto write_outputs = [&] {
    nlohmann::json j;
    j["case"] = f.case_path;
    j["conditions"] = c.aeroelastic.conditions;
    j["linear_theory"] = o.linear;
    j["overrides"] = f.overrides;
    j["tolerance"] = so.tol;
    nlohmann::json list = nlohmann::json::array();
    std::string csv =
        "mach,method,vf,freq_ratio,vf_uncertainty,flutter_mode,result,runs,vf_experiment,"
        "freq_ratio_experiment,vf_linear,freq_ratio_linear\n";
    for (const auto& p : points) {
      const FlutterCondition* e = row_at(table, p.mach);
      const FlutterCondition* l = row_at(linear, p.mach);
      list.push_back({{"mach", p.mach},
                      {"method", p.method},
                      {"vf", opt(p.vf)},
                      {"freq_ratio", opt(p.freq_ratio)},
                      {"vf_uncertainty", opt(p.uncertainty)},
                      {"limited_by", p.limited_by},
                      {"flutter_mode", p.mode},
                      {"result", p.result},
                      {"message", p.message},
                      {"runs", p.runs},
                      {"mass_ratio", e ? e->mass_ratio : 0},
                      {"vf_experiment", opt(e ? e->vf : std::nullopt)},
                      {"freq_ratio_experiment", opt(e ? e->freq_ratio : std::nullopt)},
                      {"vf_linear", opt(l ? l->vf : std::nullopt)},
                      {"freq_ratio_linear", opt(l ? l->freq_ratio : std::nullopt)}});
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", p.mach, p.method, cell(p.vf),
                         cell(p.freq_ratio), cell(p.uncertainty), p.mode, p.result, p.runs,
                         cell(e ? e->vf : std::nullopt), cell(e ? e->freq_ratio : std::nullopt),
                         cell(l ? l->vf : std::nullopt), cell(l ? l->freq_ratio : std::nullopt));
    }
    j["points"] = list;
    write_file_atomic(dir + "/boundary.json", j.dump(2) + "\n");
    write_file_atomic(dir + "/boundary.csv", csv);
  };

  SweepSignals signals;
  const auto t0 = std::chrono::steady_clock::now();
  std::map<std::string, std::optional<double>> previous;  // per method: the last V_f found
  fmt::print(
      "stillgrid boundary: {} Mach numbers x {} method(s) = {} points, {} runs at a time, "
      "in {}\n",
      machs.size(), methods.size(), points.size(), so.per_round, dir);
  for (std::size_t k = 0; k < points.size(); ++k) {
    BoundaryPoint& p = points[k];
    const FlutterCondition* e = row_at(table, p.mach);
    const FlutterCondition* l = row_at(linear, p.mach);
    SearchOptions pso = so;
    if (f.search.start <= 0)
      pso.start = std::clamp(boundary_start(p.mach, e->vf, previous[p.method],
                                            l ? l->vf : std::nullopt, c.aeroelastic.vf),
                             so.lo, so.hi);
    std::vector<std::string> sets = f.overrides;
    sets.push_back(fmt::format("aeroelastic.condition={}", p.mach));
    sets.push_back("wall.method=" + p.method);
    const std::string pdir = fmt::format("{}/{}/M{:.3f}", dir, p.method, p.mach);
    SweepContext ctx = make_sweep_context(f.case_path, pdir, sets, f);
    const auto eta = boundary_eta(points, so.per_round);
    const std::string prefix =
        fmt::format("[{}/{} M={:.3f} {}] ", k + 1, points.size(), p.mach, p.method);
    fmt::print(
        "{}start V_f = {:.4f}; elapsed {}, about {} left\n", prefix, pso.start,
        clock_text(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()),
        eta ? clock_text(*eta) : "?");
    std::fflush(stdout);
    p.result = "incomplete";
    const SearchOutcome r = search_flutter(ctx, pso, prefix);
    p.runs = int(r.runs.size());
    p.runs_done = ctx.runs_done;
    p.seconds = ctx.run_seconds;
    p.message = r.summary["search"]["message"].get<std::string>();
    if (r.stopped) {
      write_outputs();
      fmt::print(stderr,
                 "stillgrid: boundary stopped by {} at point {}/{}; finished points and runs are "
                 "kept: resume with the same command: {}\n",
                 r.stopped == SIGINT ? "SIGINT" : "SIGTERM", k + 1, points.size(), f.command);
      return 128 + r.stopped;
    }
    if (!r.failed.empty()) {
      p.result = "failed";
    } else if (r.step.kind == SearchStep::Kind::Done) {
      p.result = "found";
      p.vf = r.step.point.vf;
      p.freq_ratio = r.step.point.freq_ratio;
      p.uncertainty = r.step.uncertainty;
      p.limited_by = r.step.limited_by;
      if (r.mode.contains("label")) p.mode = r.mode["label"].get<std::string>();
      previous[p.method] = p.vf;
    } else {
      p.result = "no-bracket";
    }
    fmt::print("{}{}: {}\n", prefix, p.result, p.message);
    std::fflush(stdout);
    write_outputs();
  }
  fmt::print("\n{:>6} {:>14} {:>8} {:>8} {:>8} {:>10} {:>8} {:>8}  {}\n", "M", "method", "V_f",
             "+-", "w/w_a", "mode", "V_f exp", "V_f lin", "result");
  for (const auto& p : points) {
    const FlutterCondition* e = row_at(table, p.mach);
    const FlutterCondition* l = row_at(linear, p.mach);
    fmt::print("{:>6.3f} {:>14} {:>8} {:>8} {:>8} {:>10} {:>8} {:>8}  {}\n", p.mach, p.method,
               cell(p.vf), cell(p.uncertainty), cell(p.freq_ratio), p.mode,
               cell(e ? e->vf : std::nullopt), cell(l ? l->vf : std::nullopt), p.result);
  }
  fmt::print("boundary: {}/boundary.csv, {}/boundary.json\n", dir, dir);
  std::fflush(stdout);
  run_plot_script("plot_boundary.py", {dir}, dir + "/boundary.png");
  const bool all = std::all_of(points.begin(), points.end(),
                               [](const BoundaryPoint& p) { return p.result == "found"; });
  return all ? 0 : 2;
}

}  // namespace sg::driver
