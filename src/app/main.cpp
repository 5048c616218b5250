// stillgrid command line: run a case, benchmark the kernels.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/run.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"stillgrid: time-domain aeroelasticity on a grid that never moves"};
  app.require_subcommand(1);

  sg::app::RunOptions ro;
  auto* run = app.add_subcommand("run", "run a case (a directory with case.toml, or a .toml file)");
  run->add_option("case", ro.case_path, "case directory or file")->required();
  run->add_option("--set", ro.overrides, "override a case key: section.key=value (repeatable)");
  run->add_option("--output,-o", ro.output, "output directory (default results/<case>)");
  run->add_flag("--quiet,-q", ro.quiet, "no monitor output");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return sg::app::run_case(ro);
  } catch (const sg::InputError& e) {
    fmt::print(stderr, "stillgrid: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
