// The machinery of the flutter commands above the pure logic: a sweep directory whose V_f runs
// are child `stillgrid run` processes (reused when finished, restarted when stopped), and the
// automatic search over them. `stillgrid flutter` drives one directory, `stillgrid boundary` one
// per Mach number and wall method.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "driver/flutter.hpp"
#include "driver/flutter_search.hpp"
#include "driver/signals.hpp"

namespace sg::driver {

struct SweepContext {
  std::string case_path, dir, exe, identity, command;
  std::vector<std::string> overrides;  // passed to every run
  std::vector<std::string> launcher;   // the words before the executable (mpirun -np 4), or none
  int jobs_option = 0;
  bool rerun = false;
  double run_seconds = 0;  // wall time of the runs done (not reused) by this process
  int runs_done = 0;
};

// A sweep directory (created) for the case with these overrides; executable, --jobs, --rerun
// and the command from `o`.
SweepContext make_sweep_context(const std::string& case_path, const std::string& dir,
                                const std::vector<std::string>& overrides, const FlutterOptions& o);

struct SearchOutcome {
  SearchStep step;               // the last decision: Done, NoBracket (Run: stopped or failed)
  std::vector<FlutterRun> runs;  // every run used, reused ones included
  int reused = 0;                // finished runs found in the directory at the start
  int stopped = 0;               // the signal that stopped it, or 0
  std::string failed;            // a run that gave no result, in words
  nlohmann::json mode;           // the flutter mode: participation of the modes, label
  nlohmann::json summary;        // as written to DIR/summary.json
};

// The search in ctx.dir, starting from the finished runs there; writes DIR/summary.json.
// `prefix` starts every progress line (the boundary's point).
SearchOutcome search_flutter(SweepContext& ctx, const SearchOptions& so,
                             const std::string& prefix = "");

// SIGINT / SIGTERM caught for the lifetime of the object (forwarded to the runs, which stop
// cleanly); signal(): the last one received, 0 if none.
class SweepSignals {
 public:
  SweepSignals();
  static int signal();

 private:
  SignalScope scope_;
};

// The words of a --launcher ("mpirun -np 4"), its program found on PATH; an InputError if it is
// not there.
std::vector<std::string> launcher_words(const std::string& launcher);
// The cores this process may use (its affinity mask).
int available_cores();
// OMP_NUM_THREADS as a positive number, else 0.
int omp_threads_env();
// The case's aeroelastic.vf with these overrides.
double case_vf(const std::string& case_path, const std::vector<std::string>& overrides);
// Runs scripts/<script> with /usr/bin/python3; a failure is a warning naming `what`.
void run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     const std::string& what);
// o.search with o.range applied.
SearchOptions search_options(const FlutterOptions& o);
// A JSON file, null if absent or unreadable.
nlohmann::json read_json(const std::string& path);
// A hash of every resolved setting of the case with these overrides (a base case's included):
// what a reused run must share with the present one besides its command line.
std::string case_settings_id(const std::string& case_path,
                             const std::vector<std::string>& overrides);
// The run in `dir` was stopped by a signal and goes on from its checkpoint: summary.json says
// stopped (not diverged) and checkpoint.bin is there.
bool stopped_with_checkpoint(const std::string& dir);
// The name of a case for output directories: cases/agard445 and cases/agard445/case.toml give
// "agard445".
std::string case_stem(const std::string& case_path);
// "1m05s"
std::string clock_text(double seconds);

}  // namespace sg::driver
