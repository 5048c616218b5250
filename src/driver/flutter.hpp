// `stillgrid flutter`: a flutter sweep over the speed index V_f = U∞/(b_s ω_α √μ). Each V_f is an
// ordinary aeroelastic `stillgrid run` of the same case, a child process of this executable with
// `--set aeroelastic.vf=<v> --output DIR/vf_<v>`; the sweep runs them in parallel, shows one
// progress line per run, and from their summary.json files finds the V_f where the damping of the
// dominant response crosses zero (DIR/summary.json, a table, DIR/flutter.png).
//
// The pure parts (the --vf list, the job plan, classification of a finished run, reuse of an
// earlier one, the zero crossing and the summary) are free functions, tested without the solver.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sg::driver {

// The automatic search (driver/flutter_search.hpp): start, range, tolerance, runs per round, limit.
struct SearchOptions {
  double start = 0.3;  // the first V_f (flutter: 0 = the case's aeroelastic.vf)
  double lo = 0.1;     // the range searched
  double hi = 1.0;
  double tol = 0.005;  // relative: stop at ±0.5 %
  double step = 0.08;  // the first bracketing step (relative)
  int per_round = 2;   // runs started together (the cores)
  int max_runs = 16;
};

struct FlutterOptions {
  std::string case_path;
  std::optional<std::string> vf;       // "0.25,0.27,0.29"; none: the automatic search
  SearchOptions search{.start = 0};    // the search (start 0: the case's aeroelastic.vf)
  std::vector<double> range;           // --range low,high of the search
  std::string output;                  // default results/flutter_<case name>
  int jobs = 0;                        // 0: as many as V_f values up to the core count
  std::vector<std::string> overrides;  // passed to every run
  bool rerun = false;                  // run every V_f again even where a finished run exists
  std::string executable;              // the child executable (default /proc/self/exe); for tests
  // Each run started as `<launcher> stillgrid run ...`: "mpirun -np 4" runs each distributed
  // (docs/cluster.md); empty: the executable itself.
  std::string launcher;
  std::string command;  // the command line as typed, for the resume hint
};

// The sweep's directory: --output, or results/flutter_<case directory's or file's name>.
std::string flutter_output_dir(const FlutterOptions& o);

// Runs the sweep, or without a --vf list the search (driver/flutter_search.hpp). Returns 0 when
// every run gave a result (ok, not converged or diverged), 2 when some failed otherwise (the
// summary holds the others), 128 + the signal on SIGINT / SIGTERM; bad input (the --vf list, a
// child that exits with 1) throws InputError.
int run_flutter(const FlutterOptions& o);

// ---- pure logic --------------------------------------------------------------------------------

// The entries of a comma-separated option value, each trimmed of blanks (empty entries kept, for
// the caller to name).
std::vector<std::string> comma_list(const std::string& text);

// The --vf list: comma-separated positive numbers, no duplicates (also none that print the same
// with %.4f, as they would share a directory); sorted ascending. InputError naming --vf otherwise.
std::vector<double> parse_vf_list(const std::string& text);

// "vf_0.2500"
std::string vf_dir_name(double vf);

// Parallel runs and OpenMP threads per run on `cores` cores: --jobs if given (> 0), else from
// OMP_NUM_THREADS if set (> 0: cores / that), else one job per V_f up to the core count; never
// more jobs than V_f values; threads = max(1, cores / jobs).
struct JobPlan {
  int jobs = 1;
  int threads = 1;
};
JobPlan plan_jobs(int n_vf, int cores, int jobs_option, int omp_threads_env);

enum class RunStatus { Ok, NotConverged, Diverged, Failed };
const char* status_name(RunStatus s);  // "ok", "not-converged", "diverged", "failed"

struct FlutterRun {
  double vf = 0;
  RunStatus status = RunStatus::Failed;
  std::optional<double> damping, freq_hz, freq_ratio;  // damping: null when diverged or failed
  std::optional<double> damping_scatter;               // ± of the identified damping, if known
  std::string dir;                                     // relative to the sweep directory
  int exit_code = 0;
  bool reused = false;
  std::string error;           // why a run failed
  nlohmann::json aeroelastic;  // the run's "aeroelastic" object (mach, mass_ratio, modes, ...)
  bool stable() const { return damping && *damping > 0; }
  bool usable() const { return status != RunStatus::Failed; }
};

// A finished child: exit code (or 128 + signal) and its summary.json (null if absent or
// unreadable). Exit 0 / 2 need a finite aeroelastic.damping matching V_f (else Failed); 3 is
// Diverged (unstable, damping null); anything else Failed.
FlutterRun classify_run(double vf, int exit_code, const nlohmann::json& summary);

// What to do with DIR/vf_<v> before the sweep runs it.
enum class ReuseAction { Fresh, Reuse, Restart };
// summary: its summary.json (null if none), has_checkpoint: its checkpoint.bin exists,
// recorded_vf: the V_f the sweep recorded there when the run ended (sweep_run.json), used where
// the summary has no aeroelastic.vf. Reuse a finished run of this V_f (ok, not converged,
// diverged); restart (from its checkpoint) a run stopped by a signal, or killed before it wrote a
// summary; else run afresh. `rerun` forces Fresh.
ReuseAction reuse_action(double vf, const nlohmann::json& summary, bool has_checkpoint, bool rerun,
                         std::optional<double> recorded_vf = std::nullopt);
// The result of a reused run, from its summary alone.
FlutterRun reused_run(double vf, const nlohmann::json& summary);

// The flutter point: the first crossing of the damping from stable (ζ > 0) to unstable (ζ ≤ 0
// or diverged) with increasing V_f, over the usable runs sorted by V_f; V_f and freq_ratio are
// linear in ζ between the bracketing runs. When the unstable side diverged (no ζ), vf is null and
// `bracket` says where it lies. No crossing: null, with a note on which side the sweep lies.
struct FlutterPoint {
  std::optional<double> vf, freq_ratio;
  std::optional<std::pair<double, double>> bracket;  // the two runs around the crossing
  std::vector<double> other_crossings;  // further sign changes (V_f, interpolated or midpoint)
  std::string note;
};
FlutterPoint find_flutter_point(std::vector<FlutterRun> runs);

// DIR/summary.json: flutter_vf, freq_ratio, mach, mass_ratio, runs [...] sorted by V_f, note.
nlohmann::json flutter_summary(std::vector<FlutterRun> runs, const FlutterPoint& p);

// The table printed at the end.
std::string flutter_table(std::vector<FlutterRun> runs, const FlutterPoint& p);

// A child's progress line "step <n>/<N> ..." (leading blanks and blanks after "step" allowed):
// {n, N}; nullopt for any other line.
std::optional<std::pair<int, int>> parse_step_line(std::string_view line);

// The error line of a failed child from its stderr: the last line starting with
// "stillgrid: error: " (without that prefix), else the last non-empty line.
std::string child_error_line(const std::string& stderr_text);

}  // namespace sg::driver
