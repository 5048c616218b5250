// libFuzzer target: sg::structure::read_nastran_modes on NASTRAN files made from arbitrary bytes,
// then what an aeroelastic run does with the model (to_frame, check_modal, the thin-plate spline
// to a few planform points). The bytes are split at lines "@@": the first part is the grid (bulk
// data with GRID cards, or a nodes.csv table when it starts with "node,"), the second the modes:
// a punch file when its first character is '$', else a .f06 printout. Bad input must end in
// sg::InputError; anything else aborts (a finding).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "modal_use.hpp"
#include "structure/nastran.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& scratch_dir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / fmt::format("sg_fuzz_nastran_{}", getpid());
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << s;
  if (!f) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = text.find("\n@@\n");
  const std::string grid = cut == std::string::npos ? text : text.substr(0, cut + 1);
  const std::string modes = cut == std::string::npos ? std::string() : text.substr(cut + 4);
  const fs::path dir = scratch_dir();
  const fs::path grid_file = dir / (grid.rfind("node,", 0) == 0 ? "grid.csv" : "grid.bdf");
  const fs::path modes_file = dir / (!modes.empty() && modes[0] == '$' ? "modes.pch" : "modes.f06");
  write(grid_file, grid);
  write(modes_file, modes);
  sg::structure::ModalModel model;
  try {
    model = sg::structure::read_nastran_modes(modes_file, grid_file);
    sg::fuzz::report_ok("read_nastran_modes");
  } catch (const sg::InputError& e) {
    sg::fuzz::report("read_nastran_modes", e);
    return 0;
  }
  sg::fuzz::use_modal_model(model);
  return 0;
}
