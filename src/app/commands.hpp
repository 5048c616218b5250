// The subcommands of the command line that drive the flutter studies: their CLI11 options, which
// fill the driver's option structs (driver/flutter.hpp, driver/boundary.hpp, driver/rom.hpp).
#pragma once
#include <vector>

#include "driver/boundary.hpp"
#include "driver/flutter.hpp"
#include "driver/rom.hpp"

namespace CLI {
class App;
}

namespace sg::app {

// Adds the `flutter` subcommand to `app`, filling `o` (argv: the command line, for the resume
// hint).
CLI::App* add_flutter_command(CLI::App& app, driver::FlutterOptions& o, int argc, char** argv);
CLI::App* add_boundary_command(CLI::App& app, driver::BoundaryOptions& o, int argc, char** argv);
CLI::App* add_rom_command(CLI::App& app, driver::RomOptions& o);

// The search options --start, --range, --tol, --max-runs on a subcommand.
void add_search_options(CLI::App& f, driver::SearchOptions& s, std::vector<double>& range);

}  // namespace sg::app
