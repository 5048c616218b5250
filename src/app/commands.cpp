#include "app/commands.hpp"

#include <CLI/CLI.hpp>

#include "driver/shell.hpp"

namespace sg::app {

using driver::BoundaryOptions;
using driver::FlutterOptions;
using driver::RomOptions;
using driver::SearchOptions;
using driver::shell_quote;

void add_search_options(CLI::App& f, SearchOptions& s, std::vector<double>& range) {
  f.add_option("--start", s.start, "search: the first V_f (default: the case's aeroelastic.vf)");
  f.add_option("--range", range, "search: the V_f range searched, low,high (default 0.1,1.0)")
      ->expected(2)
      ->delimiter(',');
  f.add_option("--tol", s.tol, "search: relative tolerance on V_f (default 0.005)");
  f.add_option("--max-runs", s.max_runs, "search: most runs per flutter point (default 16)");
}

CLI::App* add_flutter_command(CLI::App& app, FlutterOptions& o, int argc, char** argv) {
  auto* f = app.add_subcommand(
      "flutter", "flutter sweep: one aeroelastic run per speed index V_f, damping zero crossing");
  f->add_option("case", o.case_path, "case directory or file")->required();
  f->add_option("--vf", o.vf,
                "speed indices V_f = U/(b w_a sqrt(mu)), comma-separated (without: the automatic "
                "search for the zero of the damping)");
  add_search_options(*f, o.search, o.range);
  f->add_option("--output,-o", o.output, "sweep directory (default results/flutter_<case>)");
  f->add_option("--jobs,-j", o.jobs,
                "parallel runs (default: one per V_f up to the core count, or cores / "
                "OMP_NUM_THREADS)");
  f->add_option("--set", o.overrides, "override a case key in every run: section.key=value");
  f->add_flag("--rerun", o.rerun, "run every V_f again, even where a finished run exists");
  f->add_option("--launcher", o.launcher,
                "start each run under this command, e.g. \"mpirun -np 4\" (docs/cluster.md)");
  f->add_option("--executable", o.executable, "the stillgrid executable of the runs")
      ->group("");  // hidden; tests substitute a stand-in
  for (int k = 0; k < argc; ++k) o.command += (k ? " " : "") + shell_quote(argv[k]);
  return f;
}

CLI::App* add_boundary_command(CLI::App& app, BoundaryOptions& o, int argc, char** argv) {
  auto* b = app.add_subcommand(
      "boundary",
      "flutter boundary: the automatic flutter search at every Mach number of the case's "
      "conditions table, for each of the wall methods given");
  FlutterOptions& f = o.flutter;
  b->add_option("case", f.case_path, "case directory or file")->required();
  b->add_option("--methods", o.methods,
                "wall methods: both (transpiration and moving-grid, the default), or a "
                "comma-separated list of transpiration, transpiration2 and moving-grid");
  b->add_option("--machs", o.machs,
                "Mach numbers of the table to run, comma-separated (default: all)");
  b->add_option("--output,-o", f.output, "boundary directory (default results/boundary_<case>)");
  b->add_option("--jobs,-j", f.jobs, "runs in parallel (default: the core count)");
  b->add_option("--set", f.overrides, "override a case key in every run: section.key=value");
  b->add_option("--linear", o.linear, "the linear-theory table shown with the results");
  b->add_flag("--rerun", f.rerun, "run everything again, even where finished runs exist");
  add_search_options(*b, f.search, f.range);
  b->add_option("--launcher", f.launcher,
                "start each run under this command, e.g. \"mpirun -np 4\" (docs/cluster.md)");
  b->add_option("--executable", f.executable, "the stillgrid executable of the runs")->group("");
  for (int k = 0; k < argc; ++k) f.command += (k ? " " : "") + shell_quote(argv[k]);
  return b;
}

CLI::App* add_rom_command(CLI::App& app, RomOptions& o) {
  auto* r = app.add_subcommand(
      "rom",
      "reduced-order flutter boundary: pulse runs per mode, identified aerodynamics, root locus");
  r->add_option("case", o.case_path, "case directory or file (with aeroelastic.conditions)")
      ->required();
  r->add_option("--machs", o.machs, "Mach numbers of the table, comma-separated (default: all)");
  r->add_option("--output,-o", o.output, "output directory (default results/rom_<case>)");
  r->add_option("--set", o.overrides, "override a case key in every run: section.key=value");
  r->add_option("--range", o.vf_range, "V_f range of the root locus, low,high (default 0.1,1.0)")
      ->expected(2)
      ->delimiter(',');
  r->add_option("--amplitude", o.amplitude, "peak generalised displacement of the pulses (1e-4)");
  r->add_option("--duration", o.duration, "seconds simulated per pulse run (0.15)");
  r->add_option("--lags", o.lags, "lag roots of the rational-function fit (8)");
  r->add_option("--jobs,-j", o.jobs,
                "pulse runs at a time, each in a process of its own (1: in this process)");
  r->add_option("--launcher", o.launcher,
                "start each pulse run under this command, e.g. \"mpirun -np 4\" (docs/cluster.md)");
  r->add_option("--linear", o.linear, "the linear-theory table shown with the results");
  r->add_option("--compare", o.compare, "a `stillgrid boundary` directory to put beside");
  r->add_flag("--continuous", o.continuous,
              "the modal equations in continuous time (default: BDF2 on the runs' step, as the "
              "time-domain runs integrate them)");
  r->add_flag("--rerun", o.rerun, "run the pulse runs again even where finished ones exist");
  return r;
}

}  // namespace sg::app
