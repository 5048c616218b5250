// stillgrid command line: run a case, benchmark the kernels.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <csignal>
#include <new>

#include "app/commands.hpp"
#include "bench/bench.hpp"
#include "core/error.hpp"
#include "driver/run.hpp"
#include "io/files.hpp"

int main(int argc, char** argv) {
  CLI::App app{"stillgrid: time-domain aeroelasticity on a grid that never moves"};
  app.require_subcommand(1);

  sg::driver::RunOptions ro;
  auto* run = app.add_subcommand("run", "run a case (a directory with case.toml, or a .toml file)");
  run->add_option("case", ro.case_path, "case directory or file")->required();
  run->add_option("--set", ro.overrides, "override a case key: section.key=value (repeatable)");
  run->add_option("--output,-o", ro.output, "output directory (default results/<case>)");
  run->add_option("--restart", ro.restart,
                  "continue the run whose output directory this is, from its checkpoint.bin");
  run->add_flag("--quiet,-q", ro.quiet, "no monitor output");
  ro.program = argc > 0 ? argv[0] : "stillgrid";

  sg::bench::BenchOptions bo;
  auto* bench = app.add_subcommand(
      "bench", "measure bandwidth and the residual, RK-stage and W-cycle cost per cell");
  bench->add_option("--json", bo.json, "also write the figures to this JSON file");
  bench->add_option("--cells", bo.cells,
                    "cells per direction of the test block (100; 64 with --kernels)");
  bench->add_flag("--kernels", bo.kernels,
                  "Google Benchmark kernel suite; other arguments go to it");
  bench->allow_extras();
  sg::driver::FlutterOptions fo;
  auto* flutter = sg::app::add_flutter_command(app, fo, argc, argv);
  sg::driver::BoundaryOptions bdo;
  auto* boundary = sg::app::add_boundary_command(app, bdo, argc, argv);
  sg::driver::RomOptions rmo;
  auto* rom = sg::app::add_rom_command(app, rmo);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help) and returns its own code per kind of error (106 for
    // a missing argument, 109 for an unknown option ...); a bad command line is bad input: 1.
    return app.exit(e) == 0 ? 0 : 1;
  }
  // A file-size limit (ulimit -f) makes a write fail with EFBIG instead of killing the process,
  // so that the writer can report the file and keep the previous one (io/files.hpp).
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    if (*run) return sg::driver::run_case(ro);
    if (*flutter) return sg::driver::run_flutter(fo);
    if (*boundary) return sg::driver::run_boundary(bdo);
    if (*rom) return sg::driver::run_rom(rmo);
    if (*bench) {
      bo.benchmark_args = bench->remaining();
      return sg::bench::run_bench(bo);
    }
  } catch (const sg::InputError& e) {
    fmt::print(stderr, "stillgrid: error: {}\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    // Files are written atomically: what was written before (the last checkpoint) is intact.
    const sg::AvailableMemory m = sg::available_memory();
    fmt::print(stderr,
               "stillgrid: error: out of memory: an allocation failed (std::bad_alloc) with "
               "{:.3g} GB available ({}) or a lower ulimit -v; files already written, the last "
               "checkpoint among them, are kept\n",
               m.bytes / 1e9, m.source);
    return 1;
  }
  return 0;
}
