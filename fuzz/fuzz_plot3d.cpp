// libFuzzer target: sg::read_plot3d on arbitrary bytes (written to a temporary file, as the reader
// takes a path), then what a Plot3D case does with the grid: whole-face far-field patches on the
// faces no connection touches, find_connections, validate_topology, and compute_geometry on every
// block. Bad input must end in sg::InputError; anything else aborts (a finding).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "gridio/plot3d.hpp"
#include "mesh/grid.hpp"
#include "mesh/metrics.hpp"

namespace {

const std::string& scratch_file() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / fmt::format("sg_fuzz_plot3d_{}.x", getpid()))
          .string();
  return path;
}

// The faces of block b that no connection starts on get a far-field patch, as a case file's
// [[grid.bc]] entries would; faces half covered by a connection stay open (validate reports them).
void add_farfield_patches(sg::Grid& g) {
  for (int b = 0; b < int(g.blocks.size()); ++b)
    for (int s = 0; s < 6; ++s) {
      bool connected = false;
      for (const auto& c : g.connections)
        connected |= c.block_a == b && c.range_a.side(g.blocks[b]) == sg::Side(s);
      if (!connected)
        g.patches.push_back(
            {b, sg::whole_face(g.blocks[b], sg::Side(s)), sg::BcType::Farfield, "farfield"});
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!out) std::abort();
  }
  sg::Grid g;
  try {
    g = sg::read_plot3d(scratch_file());
  } catch (const sg::InputError& e) {
    sg::fuzz::report("read_plot3d", e);
    return 0;
  }
  for (const auto& b : g.blocks) {
    try {
      sg::compute_geometry(b, "fuzz.x");
      sg::fuzz::report_ok("compute_geometry");
    } catch (const sg::InputError& e) {
      sg::fuzz::report("compute_geometry", e);
    }
  }
  try {
    sg::find_connections(g);
    add_farfield_patches(g);
    sg::validate_topology(g, "fuzz.x");
    sg::fuzz::report_ok("validate_topology");
  } catch (const sg::InputError& e) {
    sg::fuzz::report("validate_topology", e);
  }
  return 0;
}
