#include "driver/rom.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"
#include "driver/boundary.hpp"
#include "driver/flutter.hpp"
#include "driver/run.hpp"
#include "driver/sweep.hpp"
#include "io/case_setup.hpp"
#include "io/conditions.hpp"
#include "io/config.hpp"
#include "io/files.hpp"
#include "par/dispatch.hpp"
#include "structure/rom.hpp"

namespace sg::driver {

namespace {

// The columns of a history.csv by name.
std::map<std::string, std::vector<double>> read_columns(const std::string& path) {
  std::ifstream in(path);
  if (!in) input_error("{}: cannot read", path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string c; std::getline(ls, c, ',') && k < names.size(); ++k) {
      // strtod, not stod: a subnormal value is a number (a pulse run's unexcited modes decay to
      // 1e-310 over a long record, and std::stod throws out_of_range for it).
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end == c.c_str()) input_error("{}: '{}' in column {} is not a number", path, c, names[k]);
      cols[names[k]].push_back(v);
    }
  }
  return cols;
}

const std::vector<double>& column(const std::map<std::string, std::vector<double>>& cols,
                                  const std::string& name, const std::string& path) {
  const auto it = cols.find(name);
  if (it == cols.end()) input_error("{}: no column '{}'", path, name);
  return it->second;
}

std::string cell(const std::optional<double>& v) {
  return v ? fmt::format("{:.4f}", *v) : std::string();
}

}  // namespace

std::vector<std::string> pulse_run_sets(const RomOptions& o, double mach, int mode) {
  std::vector<std::string> sets = o.overrides;
  sets.push_back(fmt::format("aeroelastic.condition={}", mach));
  sets.push_back("wall.method=transpiration");
  sets.push_back(fmt::format("aeroelastic.duration={}", o.duration));
  sets.push_back(fmt::format("aeroelastic.pulse_amplitude={}", o.amplitude));
  // The inner iterations of a pulse run to a force change far below the pulse's own loads:
  // the case's time.force_tol (1e-5 in CL, CM) stops them after 3 cycles at this amplitude,
  // 0.2 orders of residual drop, where a coupled run goes on until the structure settles;
  // such unconverged loads left 5 % of the GAF unexplained (default grid, M = 0.96: no flutter
  // point in the range at all).
  if (std::none_of(o.overrides.begin(), o.overrides.end(),
                   [](const std::string& s) { return s.starts_with("time.force_tol="); }))
    sets.push_back(fmt::format("time.force_tol={}", 1e-4 * std::abs(o.amplitude)));
  if (mode > 0) sets.push_back(fmt::format("aeroelastic.pulse_mode={}", mode));
  return sets;
}

int run_rom(const RomOptions& o) {
  if (o.vf_range.size() != 2 || !(o.vf_range[0] > 0 && o.vf_range[1] > o.vf_range[0]))
    input_error("--range: expected 0 < low < high");
  if (!(o.duration > 0)) input_error("--duration {}: expected a positive time", o.duration);
  if (o.lags < 1 || o.lags > 12) input_error("--lags {}: expected 1 to 12", o.lags);
  const ConditionsStudy study = read_conditions_study(o.case_path, o.overrides, o.linear, o.machs,
                                                      "the reduced-order boundary");
  const CaseConfig& base = study.c;
  const std::vector<FlutterCondition>& table = study.table;
  const std::vector<FlutterCondition>& linear = study.linear;
  auto row = [](const std::vector<FlutterCondition>& t, double m) -> const FlutterCondition* {
    for (const auto& c : t)
      if (std::abs(c.mach - m) <= 5e-4) return &c;
    return nullptr;
  };
  const std::vector<double>& machs = study.machs;
  const std::string dir = o.output.empty() ? "results/rom_" + case_stem(o.case_path) : o.output;
  prepare_output_dir(dir);
  const int n = base.aeroelastic.n_modes;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  int runs_done = 0, runs_total = int(machs.size()) * n;
  double run_seconds = 0;

  nlohmann::json points = nlohmann::json::array();
  std::string csv =
      "mach,method,vf,freq_ratio,vf_uncertainty,flutter_mode,result,runs,vf_experiment,"
      "freq_ratio_experiment,vf_linear,freq_ratio_linear\n";
  // The pulse runs first (those not finished before), `jobs` at a time; then, per Mach number,
  // the identification from their files. Each Mach number's steady flow is computed once, by a
  // run that stops after it (mode 0), and its pulse runs start from it: the same bits as each
  // computing its own (RunOptions::steady_start).
  struct PulseJob {
    double mach = 0;
    int mode = 0;  // 0: the steady start
    std::string dir, key, start;
    std::string settings;  // case_settings_id of the run
    std::vector<std::string> sets;
    bool restart = false;  // stopped by a signal before: goes on from its checkpoint
  };
  std::vector<PulseJob> todo;
  auto job_of = [&](double mach, int j) {
    PulseJob p;
    p.mach = mach;
    p.mode = j;
    const std::string mdir = fmt::format("{}/M{:.3f}", dir, mach);
    p.dir = j > 0 ? fmt::format("{}/pulse_mode{}", mdir, j) : mdir + "/steady";
    if (j > 0) p.start = mdir + "/steady";
    p.sets = pulse_run_sets(o, mach, j);
    p.key = j > 0 ? "pulse velocity: BDF2\n" : "steady start\n";  // BDF2: not older runs' rate
    for (const auto& s : p.sets) p.key += s + "\n";
    // Without grid.sub_blocks the rank count cuts the grid, which changes the bits.
    if (!o.launcher.empty()) p.key += "launcher " + o.launcher + "\n";
    p.settings = case_settings_id(o.case_path, p.sets);
    return p;
  };
  // A run's record (rom_run.json): its overrides and the case's resolved settings, so that an
  // edited case file (or its base) runs it again. Records of older builds hold the overrides
  // only and are taken at their word.
  auto same_run = [&](const PulseJob& p) {
    const nlohmann::json rec = read_json(p.dir + "/rom_run.json");
    return !o.rerun && rec.is_object() && rec.value("sets", "") == p.key &&
           rec.value("settings", p.settings) == p.settings;
  };
  auto done_before = [&](const PulseJob& p) {
    const nlohmann::json s = read_json(p.dir + "/summary.json");
    return same_run(p) && s.is_object() && s.contains(p.mode > 0 ? "aeroelastic" : "steady_only") &&
           !s.contains("stopped");
  };
  // A run stopped by a signal (its record is written when it starts) goes on from its
  // checkpoint, so a stopped route loses only the work since each run's last checkpoint.
  auto stopped_before = [&](const PulseJob& p) {
    return same_run(p) && stopped_with_checkpoint(p.dir);
  };
  std::vector<PulseJob> pulses;
  for (double mach : machs) {
    prepare_output_dir(fmt::format("{}/M{:.3f}", dir, mach));
    bool fresh = false;  // a pulse run that needs the steady start
    for (int j = 1; j <= n; ++j) {
      PulseJob p = job_of(mach, j);
      if (done_before(p)) {
        fmt::print("[M={:.3f} mode {}/{}] reused {}\n", mach, j, n, p.dir);
        --runs_total;
      } else {
        p.restart = stopped_before(p);
        fresh = fresh || !p.restart;
        pulses.push_back(std::move(p));
      }
    }
    PulseJob st = job_of(mach, 0);
    st.restart = stopped_before(st);
    if (fresh && !done_before(st)) todo.push_back(std::move(st));
  }
  const std::size_t steady_jobs = todo.size();
  todo.insert(todo.end(), pulses.begin(), pulses.end());
  const int jobs = std::max(1, o.jobs);
  // The steady starts run before any pulse run: fewer of them than slots share the slots'
  // threads (the steady stage gives the same bits on any number of threads).
  const int steady_threads =
      par::threads() *
      std::max(1, jobs / std::max(1, int(std::min<std::size_t>(steady_jobs, jobs))));
  // A pulse run in a process of its own is `stillgrid run ...` (the solver's state is per
  // process), or `<launcher> stillgrid run ...` (mpirun -np 4: distributed), which needs the
  // executable by its real path. Without a launcher the child execs /proc/self/exe, the very
  // program running now even if the file has been rebuilt since, under its real name.
  const std::string self = o.executable.empty() ? "/proc/self/exe" : o.executable;
  std::error_code canon_ec;
  std::vector<std::string> launch =
      o.launcher.empty() ? std::vector<std::string>{} : launcher_words(o.launcher);
  const std::string program = launch.empty() ? self : launch.front();
  const bool in_process = jobs == 1 && o.launcher.empty();
  launch.push_back(std::filesystem::canonical(self, canon_ec).string());
  launch.insert(launch.end(), {"run", o.case_path});  // its progress to stdout.log
  std::size_t next = 0;
  std::vector<std::pair<pid_t, std::size_t>> running;  // child, index into todo
  auto start = [&](std::size_t k) {
    const PulseJob& p = todo[k];
    const double eta =
        runs_done > 0 ? run_seconds / runs_done / jobs * (runs_total - runs_done) : NAN;
    const char* how = p.restart ? " (restarted from its checkpoint)" : "";
    if (p.mode > 0)
      fmt::print("[M={:.3f} mode {}/{}] pulse run in {}{} (elapsed {}, about {} left)\n", p.mach,
                 p.mode, n, p.dir, how, clock_text(elapsed()), clock_text(eta));
    else
      fmt::print("[M={:.3f}] steady start in {}{} (elapsed {})\n", p.mach, p.dir, how,
                 clock_text(elapsed()));
    std::fflush(stdout);
    RunOptions ro;
    ro.case_path = o.case_path;
    ro.overrides = p.sets;
    (p.restart ? ro.restart : ro.output) = p.dir;
    ro.quiet = true;
    if (!p.restart) ro.steady_start = p.start;
    ro.steady_only = p.mode == 0;
    if (!p.restart) {
      // The record first, so that a run stopped by a signal is known to be this one; a stale
      // summary must not pass for its result.
      prepare_output_dir(p.dir);
      std::error_code ec;
      std::filesystem::remove(p.dir + "/summary.json", ec);
      write_file_atomic(p.dir + "/rom_run.json",
                        nlohmann::json{{"sets", p.key}, {"settings", p.settings}}.dump() + "\n");
    }
    if (in_process) return run_case(ro);
    std::vector<std::string> args = launch;
    args.insert(args.end(), {p.restart ? "--restart" : "--output", p.dir});
    for (const auto& s : ro.overrides) args.insert(args.end(), {"--set", s});
    if (ro.steady_only) args.push_back("--steady-only");
    if (!ro.steady_start.empty()) args.insert(args.end(), {"--steady-start", ro.steady_start});
    std::vector<char*> av;
    for (auto& a : args) av.push_back(a.data());
    av.push_back(nullptr);
    const std::string out_log = p.dir + "/stdout.log", err_log = p.dir + "/stderr.log";
    // The environment, a steady start's threads in it (built here: after fork only
    // async-signal-safe calls).
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e)
      if (p.mode != 0 || !std::string_view(*e).starts_with("OMP_NUM_THREADS=")) env.push_back(*e);
    if (p.mode == 0) env.push_back(fmt::format("OMP_NUM_THREADS={}", steady_threads));
    std::vector<char*> ev;
    for (auto& e : env) ev.push_back(e.data());
    ev.push_back(nullptr);
    const pid_t pid = fork();
    if (pid < 0) input_error("rom: cannot start a pulse run: {}", std::strerror(errno));
    if (pid == 0) {
      // In a process group of its own, so that a Ctrl-C on the terminal reaches only `rom`,
      // which passes it on once; and it does not outlive `rom`.
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      const int mode = O_WRONLY | O_CREAT | (p.restart ? O_APPEND : O_TRUNC);
      const int out = ::open(out_log.c_str(), mode, 0644);
      const int err = ::open(err_log.c_str(), mode, 0644);
      if (out >= 0) dup2(out, 1);
      if (err >= 0) dup2(err, 2);
      execve(program.c_str(), av.data(), ev.data());
      const char msg[] = "stillgrid: error: rom: cannot execute the pulse run\n";
      [[maybe_unused]] auto w = write(2, msg, sizeof(msg) - 1);
      _exit(127);
    }
    setpgid(pid, pid);  // also here, against the race with a first kill()
    running.emplace_back(pid, k);
    return -1;
  };
  bool forwarded = false;  // the runs were sent a signal (a second one would end them at once)
  auto stop = [&](int code) {
    if (!forwarded)
      for (const auto& r : running) ::kill(r.first, SIGTERM);
    forwarded = true;
    for (const auto& r : running) ::waitpid(r.first, nullptr, 0);
    fmt::print(stderr,
               "stillgrid: rom stopped; finished pulse runs are kept and stopped ones go on "
               "from their checkpoints: resume with the same command\n");
    return code;
  };
  auto finish = [&](std::size_t k, int code, double seconds) {
    const PulseJob& p = todo[k];
    if (code >= 128) return stop(code);
    // A steady start short of its residual drop (exit code 2) is one the pulse runs would
    // have made themselves; the identification below names it.
    if (code != 0 && !(p.mode == 0 && code == 2))
      input_error("{}: the {} ended with exit code {} (see its summary.json{})", p.dir,
                  p.mode > 0 ? "pulse run" : "steady start", code,
                  in_process ? "" : " and stderr.log");
    if (p.mode > 0) {
      run_seconds += seconds;
      ++runs_done;
    }
    return 0;
  };
  std::vector<std::chrono::steady_clock::time_point> began(todo.size());
  // SIGINT / SIGTERM: passed on to the pulse runs in processes of their own, which stop with a
  // checkpoint; `rom` waits for them (a run in this process stops by itself).
  SweepSignals signals;
  // The steady starts first, then the pulse runs that start from them.
  for (const std::size_t end : {steady_jobs, todo.size()})
    while ((next < end && !SweepSignals::signal()) || !running.empty()) {
      while (next < end && int(running.size()) < jobs && !SweepSignals::signal()) {
        began[next] = std::chrono::steady_clock::now();
        const int code = start(next);
        if (code >= 0) {  // ran in this process
          const double t =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - began[next]).count();
          if (const int c = finish(next, code, t)) return c;
        }
        ++next;
      }
      if (running.empty()) continue;
      if (const int sig = SweepSignals::signal(); sig && !forwarded) {
        for (const auto& r : running) ::kill(r.first, sig);
        forwarded = true;
      }
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, 0);
      if (pid < 0) continue;  // EINTR: a signal, passed on above
      const auto it = std::find_if(running.begin(), running.end(),
                                   [&](const auto& r) { return r.first == pid; });
      if (it == running.end()) continue;
      const std::size_t k = it->second;
      running.erase(it);
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - began[k]).count();
      if (const int c = finish(k, code, t)) return c;
    }
  if (const int sig = SweepSignals::signal()) return stop(128 + sig);

  for (std::size_t im = 0; im < machs.size(); ++im) {
    const double mach = machs[im];
    const std::string mdir = fmt::format("{}/M{:.3f}", dir, mach);
    const std::vector<std::string> sets = pulse_run_sets(o, mach);
    const CaseConfig c = load_case(o.case_path, sets);
    std::vector<structure::PulseRun> runs;
    nlohmann::json ae;
    // A pulse run whose steady start stopped short of its residual drop (solver.max_cycles)
    // pulses an unconverged flow: its response carries the flow's own drift.
    std::vector<std::string> unconverged;
    for (int j = 1; j <= n; ++j) {
      const std::string rdir = job_of(mach, j).dir;
      const nlohmann::json s = read_json(rdir + "/summary.json");
      ae = s["aeroelastic"];
      if (s.value("converged", true) == false)
        unconverged.push_back(fmt::format("{} ({:.2f} orders in {} cycles)", rdir,
                                          s.value("residual_drop_orders", 0.0),
                                          s.value("cycles", 0)));
      const auto cols = read_columns(rdir + "/history.csv");
      structure::PulseRun pr;
      pr.mode = j - 1;
      pr.dt = ae["dt_seconds"].get<double>();
      pr.xi = column(cols, fmt::format("xi{}", j), rdir + "/history.csv");
      for (int i = 1; i <= n; ++i)
        pr.q.push_back(column(cols, fmt::format("Q{}", i), rdir + "/history.csv"));
      runs.push_back(std::move(pr));
    }
    // The identified aerodynamics and the coupled model.
    const AeroelasticConfig& a = c.aeroelastic;
    const double u = ae["speed"].get<double>(), rho = ae["density"].get<double>();
    const double sqmu = std::sqrt(a.mass_ratio), to_u = a.b_s * a.omega_alpha * sqmu;
    const AeroelasticSetup setup = make_aeroelastic(c);
    structure::AeroelasticRom rom;
    rom.modes = structure::mode_params(setup.model);
    rom.b = a.b_s;
    rom.rho = rho;
    double w_max = 0;
    for (const auto& m : rom.modes) w_max = std::max(w_max, m.omega);
    const double k_max = 2 * w_max * a.b_s / (o.vf_range[0] * to_u);
    const structure::GafSamples gaf =
        structure::gaf_from_pulses(runs, a.b_s, u, 0.5 * rho * u * u, k_max);
    rom.rfa = structure::fit_rfa(gaf, {}, o.lags);
    // The continuous-time structure, then (the result) the BDF2 structure of the time-domain
    // runs on the pulse runs' step.
    const structure::RomFlutter fc =
        structure::rom_flutter(rom, o.vf_range[0] * to_u, o.vf_range[1] * to_u, 400);
    if (!o.continuous) rom.dt = runs[0].dt;
    const structure::RomFlutter f =
        o.continuous ? fc
                     : structure::rom_flutter(rom, o.vf_range[0] * to_u, o.vf_range[1] * to_u, 400);
    // The root locus over the V_f range.
    std::string locus = "vf,root,zeta,freq_ratio\n";
    for (int i = 0; i <= 100; ++i) {
      const double vf = o.vf_range[0] + (o.vf_range[1] - o.vf_range[0]) * i / 100;
      const auto roots = rom.roots(vf * to_u);
      for (std::size_t k = 0; k < roots.size(); ++k)
        locus += fmt::format("{:.5f},{},{:.6e},{:.6e}\n", vf, k + 1, roots[k].zeta,
                             roots[k].omega / a.omega_alpha);
    }
    write_file_atomic(mdir + "/root_locus.csv", locus);
    std::optional<double> vf_f, fr_f;
    if (f.speed) {
      vf_f = *f.speed / to_u;
      fr_f = *f.omega / a.omega_alpha;
    }
    std::vector<double> others;
    for (double s : f.other_speeds) others.push_back(s / to_u);
    const std::string label = f.speed ? fmt::format("branch {}", f.branch + 1) : "";
    nlohmann::json mj = {
        {"mach", mach},
        {"vf", vf_f ? nlohmann::json(*vf_f) : nlohmann::json(nullptr)},
        {"freq_ratio", fr_f ? nlohmann::json(*fr_f) : nlohmann::json(nullptr)},
        {"other_crossings_vf", others},
        {"branch", f.branch + 1},
        {"structure", o.continuous ? "continuous" : "BDF2"},
        {"vf_continuous", fc.speed ? nlohmann::json(*fc.speed / to_u) : nlohmann::json(nullptr)},
        {"freq_ratio_continuous",
         fc.speed ? nlohmann::json(*fc.omega / a.omega_alpha) : nlohmann::json(nullptr)},
        {"note", f.note},
        {"rfa_rms_error", rom.rfa.rms_error},
        {"rfa_lags", rom.rfa.beta},
        {"k_max", gaf.k.back()},
        {"pulse_speed", u},
        {"pulse_amplitude", o.amplitude},
        {"dt_seconds", runs[0].dt},
        {"unconverged_steady_starts", unconverged}};
    write_file_atomic(mdir + "/rom.json", mj.dump(2) + "\n");
    for (const std::string& u : unconverged)
      fmt::print(
          "[M={:.3f}] warning: the steady start of {} did not reach its residual drop: the model "
          "is identified about an unconverged flow (raise solver.max_cycles, or see "
          "docs/validation.md §5)\n",
          mach, u);
    const FlutterCondition* e = row(table, mach);
    const FlutterCondition* l = row(linear, mach);
    auto opt = [](const std::optional<double>& v) {
      return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    points.push_back({{"mach", mach},
                      {"method", "reduced-order"},
                      {"vf", opt(vf_f)},
                      {"freq_ratio", opt(fr_f)},
                      {"vf_uncertainty", nullptr},
                      {"flutter_mode", label},
                      {"result", f.speed ? "found" : "no-bracket"},
                      {"message", f.note},
                      {"runs", n},
                      {"mass_ratio", e->mass_ratio},
                      {"vf_experiment", opt(e->vf)},
                      {"freq_ratio_experiment", opt(e->freq_ratio)},
                      {"vf_linear", opt(l ? l->vf : std::nullopt)},
                      {"freq_ratio_linear", opt(l ? l->freq_ratio : std::nullopt)}});
    csv +=
        fmt::format("{},reduced-order,{},{},,{},{},{},{},{},{},{}\n", mach, cell(vf_f), cell(fr_f),
                    label, f.speed ? "found" : "no-bracket", n, cell(e->vf), cell(e->freq_ratio),
                    cell(l ? l->vf : std::nullopt), cell(l ? l->freq_ratio : std::nullopt));
    fmt::print(
        "[M={:.3f}] reduced-order: V_f = {}, w_f/w_a = {} ({}; fit error {:.2e}; continuous-time "
        "structure: {}, {}){}\n",
        mach, cell(vf_f), cell(fr_f), f.speed ? label : f.note, rom.rfa.rms_error,
        cell(fc.speed ? std::optional(*fc.speed / to_u) : std::nullopt),
        cell(fc.speed ? std::optional(*fc.omega / a.omega_alpha) : std::nullopt),
        others.empty() ? ""
                       : fmt::format("; other crossings at V_f = {:.4f}", fmt::join(others, ", ")));
    std::fflush(stdout);
    nlohmann::json j = {{"case", o.case_path}, {"method", "reduced-order"}, {"points", points}};
    // The time-domain points of a boundary directory, beside.
    if (!o.compare.empty()) {
      const nlohmann::json b = read_json(o.compare + "/boundary.json");
      if (b.is_object() && b.contains("points"))
        for (const auto& p : b["points"]) j["points"].push_back(p);
    }
    write_file_atomic(dir + "/boundary.json", j.dump(2) + "\n");
    write_file_atomic(dir + "/boundary.csv", csv);
  }
  fmt::print("reduced-order boundary: {}/boundary.csv ({} pulse runs, {} s of runs, {} in all)\n",
             dir, runs_done, std::lround(run_seconds), clock_text(elapsed()));
  run_plot_script("plot_boundary.py", {dir}, dir + "/boundary.png");
  return 0;
}

}  // namespace sg::driver
