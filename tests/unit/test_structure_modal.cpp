// Modal data format: the reference AGARD 445.6 files load as they are, write/read round trip is
// bit-exact and atomic, axis maps, and one test per input error with its message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "structure/modal.hpp"

namespace {

using namespace sg;
using namespace sg::structure;
namespace fs = std::filesystem;

const fs::path kRefModes = fs::path(STILLGRID_DATA_DIR) / "agard445_modes";

std::string tmp_prefix() {
  return "sg_structure_modal_" + std::to_string(::getpid()) + "_";
}

// Removes this process's scratch directories at exit.
struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec))
      if (e.path().filename().string().rfind(tmp_prefix(), 0) == 0) fs::remove_all(e.path(), ec);
  }
} cleanup;

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("sg_structure_modal_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

const std::string kNodes = "# three nodes\nnode,x_m,y_m,z_m\n1,0,0,0\n2,1,0,0\n3,0,1,0\n";
std::string mode_text(const std::string& params, const std::string& rows) {
  return "# Mode 1 (test): " + params + "\nnode,ux,uy,uz\n" + rows;
}
const std::string kParams = "natural frequency = 10 Hz; generalized mass = 2; damping = 0.01";
const std::string kRows = "1,0,0,0\n2,0,0,0.5\n3,0,0,1\n";

// A three-node modal directory with the given files; returns its path.
fs::path small_dir(const std::string& name, const std::string& nodes, const std::string& mode1) {
  const fs::path d = fresh_dir(name);
  if (!nodes.empty()) put(d / "nodes.csv", nodes);
  if (!mode1.empty()) put(d / "mode1.csv", mode1);
  return d;
}

std::string error_of(const fs::path& dir) {
  try {
    read_modal(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_error(const fs::path& dir, const std::string& part) {
  const std::string msg = error_of(dir);
  EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

TEST(StructureModal, ReadsReferenceAgardFilesAsIs) {
  const ModalModel m = read_modal(kRefModes);
  ASSERT_EQ(m.nodes.size(), 121u);
  ASSERT_EQ(m.modes.size(), 4u);
  const double f[4] = {9.5992, 38.165, 48.3482, 91.5448};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(m.modes[k].freq_hz, f[k]);
    EXPECT_EQ(m.modes[k].gen_mass, 1.0);
    EXPECT_EQ(m.modes[k].damping, 0.0);
    EXPECT_EQ(m.modes[k].name, "mode" + std::to_string(k + 1));
    EXPECT_EQ(m.modes[k].shape.size(), 121u);
  }
  EXPECT_EQ(m.nodes[10].x, 0.557784);  // node 11: root trailing edge
  EXPECT_EQ(m.nodes[120].y, 0.762);    // node 121: tip trailing edge
  EXPECT_EQ(m.modes[0].shape[120].z, 2.1763);
  EXPECT_EQ(m.modes[0].shape[2].z, 0.0);  // node 3: clamped
  EXPECT_EQ(m.modes[1].shape[0].z, -0.0238033);
}

TEST(StructureModal, WriteReadRoundTripIsBitExactAndReplacesAtomically) {
  ModalModel m;
  for (int i = 0; i < 5; ++i) m.nodes.push_back({0.1 * i + 1e-17, 1.0 / 3 * i, 0});
  for (int k = 0; k < 3; ++k) {
    Mode md{"bending " + std::to_string(k), 9.5992 * (k + 1) / 3, 0.7 + k, 0.01 * k, {}};
    for (int i = 0; i < 5; ++i) md.shape.push_back({1e-12 * i, -2.0 / 7 * i, std::sqrt(2.0) * k});
    m.modes.push_back(md);
  }
  const fs::path dir = fresh_dir("roundtrip") / "modes";
  write_modal(m, dir);
  const ModalModel r = read_modal(dir);
  ASSERT_EQ(r.nodes.size(), m.nodes.size());
  ASSERT_EQ(r.modes.size(), m.modes.size());
  auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(bits(r.nodes[i][d]), bits(m.nodes[i][d]));
  for (std::size_t k = 0; k < m.modes.size(); ++k) {
    EXPECT_EQ(r.modes[k].name, m.modes[k].name);
    EXPECT_EQ(bits(r.modes[k].freq_hz), bits(m.modes[k].freq_hz));
    EXPECT_EQ(bits(r.modes[k].gen_mass), bits(m.modes[k].gen_mass));
    EXPECT_EQ(bits(r.modes[k].damping), bits(m.modes[k].damping));
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ(bits(r.modes[k].shape[i][d]), bits(m.modes[k].shape[i][d]));
  }
  // Writing a 1-mode model over it replaces the whole set: mode2/mode3 are gone, no temporaries
  // are left next to it.
  ModalModel one = m;
  one.modes.resize(1);
  write_modal(one, dir);
  EXPECT_EQ(read_modal(dir).modes.size(), 1u);
  EXPECT_FALSE(fs::exists(dir / "mode2.csv"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.parent_path())) ++entries, (void)e;
  EXPECT_EQ(entries, 1);
}

TEST(StructureModal, WriteRefusesToReplaceForeignDirectory) {
  const fs::path dir = fresh_dir("foreign");
  put(dir / "notes.txt", "keep me");
  ModalModel m;
  m.nodes = {{0, 0, 0}};
  m.modes = {Mode{"m", 1, 1, 0, {{0, 0, 1}}}};
  try {
    write_modal(m, dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
}

TEST(StructureModal, AxisMapToCfdFrame) {
  ModalModel m;
  m.nodes = {{1, 2, 3}};
  m.modes = {Mode{"m", 1, 1, 0, {{0.1, 0.2, 0.3}}}};
  const ModalModel c = to_frame(m, kFileToCfd);
  EXPECT_EQ(c.nodes[0].x, 1);
  EXPECT_EQ(c.nodes[0].y, 3);  // normal
  EXPECT_EQ(c.nodes[0].z, 2);  // span
  EXPECT_EQ(c.modes[0].shape[0].y, 0.3);
  const ModalModel h = to_frame(m, kFileToCfd, {1, 1, -1});
  EXPECT_EQ(h.nodes[0].z, -2);
  EXPECT_THROW(to_frame(m, {0, 0, 1}), InputError);
  EXPECT_THROW(to_frame(m, {0, 1, 2}, {1, 2, 1}), InputError);
}

TEST(StructureModal, SmallDirectoryReadsWithNameAndUnits) {
  const fs::path d =
      small_dir("ok", kNodes, "# name = first bending\n" + mode_text(kParams, kRows));
  put(d / "mode2.csv",
      mode_text("natural frequency = 6.283185307179586 rad/s; generalized mass = 1 kg; damping = 0",
                "3,0,0,1\n1,0,0,0\n2,0,0,2\n"));
  const ModalModel m = read_modal(d);
  ASSERT_EQ(m.modes.size(), 2u);
  EXPECT_EQ(m.modes[0].name, "first bending");
  EXPECT_EQ(m.modes[0].freq_hz, 10);
  EXPECT_EQ(m.modes[0].gen_mass, 2);
  EXPECT_EQ(m.modes[0].damping, 0.01);
  EXPECT_NEAR(m.modes[1].freq_hz, 1.0, 1e-15);
  EXPECT_EQ(m.modes[1].shape[1].z, 2);  // rows matched by node id, not by order
}

TEST(StructureModalErrors, MissingFiles) {
  expect_error(fresh_dir("nodir") / "nothing", "modal directory not found");
  expect_error(small_dir("nonodes", "", mode_text(kParams, kRows)), "nodes.csv: cannot open");
  expect_error(small_dir("nomode", kNodes, ""), "mode1.csv: missing file");
  const fs::path gap = small_dir("gap", kNodes, mode_text(kParams, kRows));
  put(gap / "mode3.csv", mode_text(kParams, kRows));
  expect_error(gap, "mode2.csv: missing file");
}

TEST(StructureModalErrors, HeadersAndColumns) {
  expect_error(small_dir("hdr", "node,x,y,z\n1,0,0,0\n", mode_text(kParams, kRows)),
               "nodes.csv: header must start with 'node,x_m,y_m,z_m'");
  expect_error(small_dir("cols", kNodes, mode_text(kParams, "1,0,0\n2,0,0,0\n3,0,0,0\n")),
               "mode1.csv:3: expected 4 columns as in the header, got 3");
}

TEST(StructureModalErrors, NonNumericValue) {
  expect_error(small_dir("nan", kNodes, mode_text(kParams, "1,0,0,0\n2,0,0,abc\n3,0,0,1\n")),
               "mode1.csv:4: column 'uz': expected a number, got 'abc'");
  expect_error(small_dir("badid", "node,x_m,y_m,z_m\n1,0,0,0\nx2,1,0,0\n3,0,1,0\n",
                         mode_text(kParams, kRows)),
               "nodes.csv:3: column 'node': expected an integer node id, got 'x2'");
}

TEST(StructureModalErrors, WrongNodeCount) {
  expect_error(small_dir("count", kNodes, mode_text(kParams, "1,0,0,0\n2,0,0,1\n")),
               "mode1.csv: expected 3 node rows as in nodes.csv, got 2");
}

TEST(StructureModalErrors, DuplicatedAndUnknownNodeIds) {
  expect_error(small_dir("dupnode", "node,x_m,y_m,z_m\n1,0,0,0\n2,1,0,0\n2,0,1,0\n",
                         mode_text(kParams, kRows)),
               "nodes.csv:4: node id 2 given twice");
  expect_error(small_dir("dupmode", kNodes, mode_text(kParams, "1,0,0,0\n1,0,0,0\n3,0,0,1\n")),
               "mode1.csv:4: node id 1 given twice");
  expect_error(small_dir("unknown", kNodes, mode_text(kParams, "1,0,0,0\n7,0,0,0\n3,0,0,1\n")),
               "mode1.csv:4: node id 7 is not in nodes.csv");
}

TEST(StructureModalErrors, MissingOrBadModeParameters) {
  expect_error(small_dir("nofreq", kNodes, mode_text("generalized mass = 1; damping = 0", kRows)),
               "mode1.csv: missing comment key 'natural frequency");
  expect_error(
      small_dir("unit", kNodes,
                mode_text("natural frequency = 3 rpm; generalized mass = 1; damping = 0", kRows)),
      "expected unit Hz or rad/s, got 'rpm'");
  expect_error(
      small_dir("nomass", kNodes, mode_text("natural frequency = 3 Hz; damping = 0", kRows)),
      "missing comment key 'generalized mass");
  expect_error(
      small_dir("zeromass", kNodes,
                mode_text("natural frequency = 3 Hz; generalized mass = 0; damping = 0", kRows)),
      "comment key 'generalized mass': expected a positive value, got 0");
  expect_error(
      small_dir("negzeta", kNodes,
                mode_text("natural frequency = 3 Hz; generalized mass = 1; damping = -0.1", kRows)),
      "comment key 'damping': expected a damping ratio >= 0, got -0.1");
  expect_error(small_dir("nozeta", kNodes,
                         mode_text("natural frequency = 3 Hz; generalized mass = 1", kRows)),
               "missing comment key 'damping");
  expect_error(
      small_dir("twice", kNodes, "# natural frequency = 4 Hz\n" + mode_text(kParams, kRows)),
      "comment key 'natural frequency' given twice");
}

}  // namespace
