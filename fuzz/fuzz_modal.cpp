// libFuzzer target: sg::structure::read_modal on a modal directory made from arbitrary bytes, then
// what an aeroelastic run does with the model: to_frame into the CFD frame, check_modal, and the
// thin-plate spline from the nodes to a few points of the planform (interpolate_modes). The bytes
// are split at lines "@@": the first part is nodes.csv, the next ones mode1.csv, mode2.csv, ...
// (at most 4), so that the fuzzer can reach the cross-file checks (node ids, row counts). Bad
// input must end in sg::InputError; anything else aborts (a finding).
#include <unistd.h>

#include <algorithm>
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
#include "structure/modal.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& scratch_dir() {
  static const fs::path dir = fs::temp_directory_path() / fmt::format("sg_fuzz_modal_{}", getpid());
  return dir;
}

// The parts of `text` between lines "@@" (the last part runs to the end).
std::vector<std::string> parts(const std::string& text) {
  std::vector<std::string> out(1);
  std::size_t p = 0;
  while (p <= text.size()) {
    const std::size_t e = std::min(text.find('\n', p), text.size());
    const std::string line = text.substr(p, e - p);
    if (line == "@@")
      out.emplace_back();
    else
      out.back() += line + (e < text.size() ? "\n" : "");
    p = e + 1;
  }
  return out;
}

void write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << s;
  if (!f) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> files =
      parts(std::string(reinterpret_cast<const char*>(data), size));
  const fs::path& dir = scratch_dir();
  fs::remove_all(dir);
  fs::create_directories(dir);
  write(dir / "nodes.csv", files[0]);
  for (std::size_t m = 1; m < files.size() && m <= 4; ++m)
    write(dir / fmt::format("mode{}.csv", m), files[m]);
  sg::structure::ModalModel model;
  try {
    model = sg::structure::read_modal(dir);
    sg::fuzz::report_ok("read_modal");
  } catch (const sg::InputError& e) {
    sg::fuzz::report("read_modal", e);
    return 0;
  }
  sg::fuzz::use_modal_model(model);
  return 0;
}
