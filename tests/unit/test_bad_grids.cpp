// Bad grids and output locations: truncated and inconsistent Plot3D files, non-finite
// coordinates, folded cells, connections that do not match, [[grid.bc]] entries for missing
// blocks, missing or non-CGNS grid files, unwritable output directories. Each is one InputError
// that names the file, block, cell or directory and what was expected.
#include <cgnslib.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "../support/scratch.hpp"
#include "core/error.hpp"
#include "gridio/cgns_io.hpp"
#include "gridio/plot3d.hpp"
#include "io/case_setup.hpp"
#include "io/config.hpp"
#include "io/files.hpp"
#include "mesh/metrics.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

using testing::error_of;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Box of n cells spanning [x0, x0 + n.i] x [0, n.j] x [0, n.k], unit spacing.
Block box(const std::string& name, Index3 n, real x0 = 0) {
  Block b{name, n, {}};
  b.nodes.resize(std::size_t(n.i + 1) * (n.j + 1) * (n.k + 1));
  for (int k = 0; k <= n.k; ++k)
    for (int j = 0; j <= n.j; ++j)
      for (int i = 0; i <= n.i; ++i) b.node(i, j, k) = {x0 + i, real(j), real(k)};
  return b;
}

// Two boxes meeting at x = 2 (block1 imax against block2 imin), as a Plot3D file holds them.
Grid two_boxes(real gap = 0) {
  Grid g;
  g.blocks.push_back(box("block1", {2, 1, 1}));
  g.blocks.push_back(box("block2", {2, 1, 1}, 2 + gap));
  return g;
}

void put_i32(std::string& s, std::int32_t v) {
  const auto u = std::bit_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) s.push_back(char(u >> (8 * k)));
}
void put_f64(std::string& s, double v) {
  const auto u = std::bit_cast<std::uint64_t>(v);
  for (int k = 0; k < 8; ++k) s.push_back(char(u >> (8 * k)));
}

class BadGrids : public testing::ScratchDirTest {
 protected:
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(path(name), std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  // A case.toml for a Plot3D grid with whole-face [[grid.bc]] entries, loaded and built.
  std::string case_error(const std::string& grid, const std::string& bcs) const {
    write("case.toml", "[grid]\ntype = \"plot3d\"\nfile = \"" + grid + "\"\n" + bcs);
    return error_of([&] { make_case_grid(load_case(dir_.string())); });
  }
};

// Far field on every outer face of two_boxes(); the faces at x = 2 are left to the connection.
std::string outer_bcs() {
  std::string s;
  for (const char* face : {"imin", "jmin", "jmax", "kmin", "kmax"})
    s += fmt::format("[[grid.bc]]\nblock = 1\nface = \"{}\"\ntype = \"farfield\"\n", face);
  for (const char* face : {"imax", "jmin", "jmax", "kmin", "kmax"})
    s += fmt::format("[[grid.bc]]\nblock = 2\nface = \"{}\"\ntype = \"farfield\"\n", face);
  return s;
}

TEST_F(BadGrids, ValidPlot3dCaseBuilds) {
  write_plot3d(path("g.x"), two_boxes());
  write("case.toml", "[grid]\ntype = \"plot3d\"\nfile = \"g.x\"\n" + outer_bcs());
  const Grid g = make_case_grid(load_case(dir_.string()));
  EXPECT_EQ(g.connections.size(), 2u);
  for (const auto& b : g.blocks) EXPECT_NO_THROW(compute_geometry(b, path("g.x")));
}

TEST_F(BadGrids, TruncatedPlot3d) {
  write_plot3d(path("g.x"), two_boxes());
  std::string bytes = read("g.x");
  bytes.resize(bytes.size() - 50);
  write("cut.x", bytes);
  // Block 2 has 12 nodes: 288 bytes of coordinates, 46 of them gone with the end marker.
  const std::string msg = case_error("cut.x", outer_bcs());
  EXPECT_EQ(msg,
            path("cut.x") + ": block 2: expected 3*12 float64 coordinates, file ends after 30");
  // Cut inside the header.
  write("head.x", bytes.substr(0, 10));
  EXPECT_TRUE(contains(case_error("head.x", outer_bcs()), path("head.x") + ": "));
}

TEST_F(BadGrids, Plot3dSizesThatDoNotMatchTheData) {
  // The header says 3 x 2 x 2 nodes, the data hold 2 x 2 x 2 nodes' worth.
  std::string numbers;
  for (int n = 0; n < 24; ++n) numbers += "0 ";
  write("g.xyz", "1\n3 2 2\n" + numbers + "\n");
  std::string msg = error_of([&] { read_plot3d(path("g.xyz")); });
  EXPECT_EQ(msg, path("g.xyz") + ": block 1: expected 3*12 coordinates, file ends after 24");
  // More data than the header declares.
  write("more.xyz", "1\n2 2 2\n" + numbers + "\n1\n");
  msg = error_of([&] { read_plot3d(path("more.xyz")); });
  EXPECT_EQ(msg, path("more.xyz") + ": line 4: trailing data '1' after the last block");
  // Dimensions that cannot be a grid.
  write("zero.xyz", "1\n3 1 2\n");
  msg = error_of([&] { read_plot3d(path("zero.xyz")); });
  EXPECT_EQ(msg, path("zero.xyz") +
                     ": block 1: dimensions 3 x 1 x 2, expected at least 2 nodes per direction");
  // Found by fuzz_plot3d: a dimension above 2^31 was cut to int (here to 0 nodes) and passed on
  // as a block of -1 cells, which failed later with std::length_error.
  write("big.xyz", "1\n17179869184 2 2\n");
  msg = error_of([&] { read_plot3d(path("big.xyz")); });
  EXPECT_EQ(msg, path("big.xyz") +
                     ": block 1: dimensions 17179869184 x 2 x 2 are too large (corrupt header?)");
  std::string raw;
  put_i32(raw, 1);
  for (int d : {1 << 20, 1 << 20, 1 << 20}) put_i32(raw, d);
  write("huge.x", raw);
  EXPECT_TRUE(contains(error_of([&] { read_plot3d(path("huge.x")); }),
                       "dimensions 1048576 x 1048576 x 1048576 are too large"));
}

// Found by fuzz_plot3d: NaN coordinates reached the float-to-integer keys of the connection
// search (undefined behaviour). The reader now names the node.
TEST_F(BadGrids, NonFiniteCoordinates) {
  const Grid g = two_boxes();
  std::string raw;
  put_i32(raw, 2);
  for (const auto& b : g.blocks)
    for (int d = 0; d < 3; ++d) put_i32(raw, b.cells[d] + 1);
  for (int b = 0; b < 2; ++b)
    for (int d = 0; d < 3; ++d)
      for (std::size_t p = 0; p < g.blocks[b].nodes.size(); ++p)
        put_f64(raw, b == 1 && d == 1 && p == 4 ? std::numeric_limits<double>::quiet_NaN()
                                                : g.blocks[b].nodes[p][d]);
  write("nan.x", raw);
  std::string msg = error_of([&] { read_plot3d(path("nan.x")); });
  EXPECT_EQ(msg,
            path("nan.x") + ": block 2: node (1,1,0) has y = nan, expected a finite coordinate");
  // The same guard in the topology code, for grids that come from elsewhere.
  Grid bad = two_boxes();
  bad.blocks[0].node(2, 0, 1).z = std::numeric_limits<double>::infinity();
  msg = error_of([&] { find_connections(bad); });
  EXPECT_EQ(msg,
            "find_connections: block 'block1': node (2,0,1) has z = inf, expected a finite "
            "coordinate");
  msg = error_of([&] { validate_topology(bad, "grid.cgns"); });
  EXPECT_EQ(msg,
            "grid.cgns: block 'block1': node (2,0,1) has z = inf, expected a finite "
            "coordinate");
}

TEST_F(BadGrids, FoldedCellNamesBlockAndCell) {
  Grid g = two_boxes();
  // The far nodes of block1 pulled back behind the middle ones: cell (1, 0, 0) turns inside out.
  for (int k = 0; k <= 1; ++k)
    for (int j = 0; j <= 1; ++j) g.blocks[0].node(2, j, k).x = 0.5;
  write_plot3d(path("folded.x"), g);
  const Grid r = read_plot3d(path("folded.x"));
  const std::string msg = error_of([&] { compute_geometry(r.blocks[0], path("folded.x")); });
  EXPECT_TRUE(contains(msg, path("folded.x") + ": block 'block1': cell (1, 0, 0) at (0.75, 0.5, "
                                               "0.5) has volume -5.000e-01; expected a positive "
                                               "volume"))
      << msg;
  EXPECT_NO_THROW(compute_geometry(r.blocks[1], path("folded.x")));
}

TEST_F(BadGrids, LeftHandedBlock) {
  Grid g;
  g.blocks.push_back(box("block1", {1, 1, 1}));
  for (auto& p : g.blocks[0].nodes) p.x = -p.x;
  const std::string msg = error_of([&] { compute_geometry(g.blocks[0], "mirror.x"); });
  EXPECT_TRUE(contains(msg, "mirror.x: block 'block1': cell (0, 0, 0)")) << msg;
  EXPECT_TRUE(contains(msg, "right-handed i, j, k")) << msg;
}

TEST_F(BadGrids, Plot3dFacesThatDoNotMeet) {
  // block2 starts 0.01 past the end of block1: no connection is found, the faces stay open.
  write_plot3d(path("gap.x"), two_boxes(0.01));
  const std::string msg = case_error("gap.x", outer_bcs());
  EXPECT_EQ(msg, path("gap.x") +
                     ": block 'block1' face imax: the face of cell (1,0,0) is not "
                     "covered, expected a boundary patch or connection");
}

TEST_F(BadGrids, BcWhereTheBlocksMeet) {
  write_plot3d(path("g.x"), two_boxes());
  // A wall on block1 imax takes the face the connection would have used: block2 imin stays open.
  const std::string msg =
      case_error("g.x", outer_bcs() + "[[grid.bc]]\nblock = 1\nface = \"imax\"\ntype = \"wall\"\n");
  EXPECT_TRUE(contains(msg, path("g.x") + ": block 'block2' face imin: the face of cell (0,0,0) is "
                                          "not covered"))
      << msg;
}

// Connections read from a CGNS file, checked by validate_topology.
TEST_F(BadGrids, CgnsConnectionsThatDoNotMatch) {
  Grid g = two_boxes();
  g.blocks[1] = box("block2", {2, 1, 1}, 2.5);  // 0.5 away from block1's imax face
  for (int b = 0; b < 2; ++b)
    for (int s = 0; s < 6; ++s)
      if (!(b == 0 && s == 1) && !(b == 1 && s == 0))
        g.patches.push_back({b, whole_face(g.blocks[b], Side(s)), BcType::Farfield, "far"});
  Connection c{
      0,         1,    whole_face(g.blocks[0], Side::IMax), whole_face(g.blocks[1], Side::IMin),
      {1, 2, 3}, "cut"};
  g.connections = {c, reverse_connection(c)};
  write_cgns(path("apart.cgns"), g);
  std::string msg =
      error_of([&] { validate_topology(read_cgns(path("apart.cgns")), path("apart.cgns")); });
  EXPECT_EQ(msg,
            path("apart.cgns") +
                ": connection 'cut' (block 'block1' imax -> block 'block2' imin): node (2,0,0) "
                "of block 'block1' and node (0,0,0) of block 'block2' are 0.5 apart, "
                "expected coincident (within 0.0001 of the local cell size 1)");

  // A donor range that the transform does not reach.
  const std::vector<BoundaryPatch> patches = std::move(g.patches);
  g.patches.clear();                          // connections are checked before coverage
  g.blocks[1] = box("block2", {2, 2, 1}, 2);  // block2's imin face is twice as wide
  Connection bad = c;
  bad.range_b = whole_face(g.blocks[1], Side::IMin);
  g.connections = {bad};
  msg = error_of([&] { validate_topology(g, "g.cgns"); });
  EXPECT_EQ(msg,
            "g.cgns: connection 'cut' (block 'block1' imax -> block 'block2' imin): donor "
            "range (0,0,0)-(0,2,1) does not match range (2,0,0)-(2,1,1) under transform "
            "[1,2,3], expected donor end (0,1,1)");
  g.blocks[1] = box("block2", {2, 1, 1}, 2);
  g.patches = patches;
  // A transform that maps the face normal the wrong way.
  bad = c;
  bad.transform = {-1, 2, 3};
  g.connections = {bad, reverse_connection(bad)};
  msg = error_of([&] { validate_topology(g, "g.cgns"); });
  EXPECT_TRUE(contains(msg,
                       "g.cgns: connection 'cut' (block 'block1' imax -> block 'block2' "
                       "imin): transform [-1,2,3] maps the face normal to -1, expected 1"))
      << msg;
  // One side only.
  g.connections = {c};
  msg = error_of([&] { validate_topology(g, "g.cgns"); });
  EXPECT_TRUE(contains(msg,
                       "g.cgns: connection 'cut' (block 'block1' imax -> block 'block2' "
                       "imin): no reverse connection, expected one from block 'block2'"))
      << msg;
}

// Found by fuzz_cgns: a point range holding INT_MIN overflowed in the 1-based to 0-based
// conversion (undefined behaviour). Ranges are now checked against the zone first.
TEST_F(BadGrids, CgnsRangesOutsideTheZone) {
  auto write_box = [&](const std::string& file, const cgsize_t bc[6], const cgsize_t donor[6]) {
    int fn = 0, base = 0, zone = 0, id = 0;
    ASSERT_EQ(cg_open(path(file).c_str(), CG_MODE_WRITE, &fn), CG_OK);
    ASSERT_EQ(cg_base_write(fn, "Base", 3, 3, &base), CG_OK);
    cgsize_t size[9] = {2, 2, 2, 1, 1, 1, 0, 0, 0};
    ASSERT_EQ(cg_zone_write(fn, base, "box", size, CGNS_ENUMV(Structured), &zone), CG_OK);
    const Block b = box("box", {1, 1, 1});
    static const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int d = 0; d < 3; ++d) {
      std::vector<double> c;
      for (const auto& p : b.nodes) c.push_back(p[d]);
      ASSERT_EQ(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), names[d], c.data(), &id),
                CG_OK);
    }
    ASSERT_EQ(cg_boco_write(fn, base, zone, "wall", CGNS_ENUMV(BCWallInviscid),
                            CGNS_ENUMV(PointRange), 2, bc, &id),
              CG_OK);
    if (donor) {
      const cgsize_t range[6] = {2, 1, 1, 2, 2, 2};
      const int transform[3] = {1, 2, 3};
      ASSERT_EQ(cg_1to1_write(fn, base, zone, "cut", "box", range, donor, transform, &id), CG_OK);
    }
    ASSERT_EQ(cg_close(fn), CG_OK);
  };
  const cgsize_t int_min = std::numeric_limits<int>::min();
  const cgsize_t bad_bc[6] = {int_min, 1, 1, 1, 2, 2};
  write_box("bc.cgns", bad_bc, nullptr);
  std::string msg = error_of([&] { read_cgns(path("bc.cgns")); });
  EXPECT_EQ(msg, path("bc.cgns") +
                     ": zone 'box': BC 'wall' range (-2147483648,1,1)-(1,2,2) lies "
                     "outside the zone (nodes 1..2 x 1..2 x 1..2)");
  const cgsize_t imin[6] = {1, 1, 1, 1, 2, 2};
  const cgsize_t int_max = std::numeric_limits<int>::max();
  const cgsize_t bad_donor[6] = {1, 1, int_max - 1, 1, 2, int_max};  // the size of the range
  write_box("donor.cgns", imin, bad_donor);
  msg = error_of([&] { read_cgns(path("donor.cgns")); });
  EXPECT_EQ(msg, path("donor.cgns") +
                     ": zone 'box': connection 'cut' donor range "
                     "(1,1,2147483646)-(1,2,2147483647) lies outside the zone "
                     "(nodes 1..2 x 1..2 x 1..2)");
}

TEST_F(BadGrids, BcForABlockThatDoesNotExist) {
  write_plot3d(path("g.x"), two_boxes());
  const std::string msg =
      case_error("g.x", outer_bcs() + "[[grid.bc]]\nblock = 3\nface = \"imin\"\ntype = \"wall\"\n");
  EXPECT_EQ(msg, (dir_ / "case.toml").string() + ": grid.bc names block 3 but " + path("g.x") +
                     " has 2 blocks");
}

TEST_F(BadGrids, MissingAndForeignGridFiles) {
  std::string msg = case_error("missing.x", outer_bcs());
  EXPECT_EQ(msg, path("missing.x") + ": no such file");
  write("case.toml", "[grid]\ntype = \"cgns\"\nfile = \"g.cgns\"\n");
  write("g.cgns", "this is not an HDF5 file\n");
  msg = error_of([&] { make_case_grid(load_case(dir_.string())); });
  EXPECT_EQ(msg, path("g.cgns") + ": not a CGNS file");
  write("empty.x", "");
  EXPECT_EQ(case_error("empty.x", ""), path("empty.x") + ": file is empty");
}

// Tests run as root, so permissions cannot make a directory unwritable: the output directory is
// put under a regular file instead.
TEST_F(BadGrids, UnwritableOutputDirectory) {
  write("results", "a file, not a directory\n");
  std::string msg = error_of([&] { prepare_output_dir(path("results/naca0012")); });
  EXPECT_TRUE(contains(msg, path("results/naca0012") + ": cannot create the output directory: "))
      << msg;
  msg = error_of([&] { prepare_output_dir(path("results")); });
  EXPECT_TRUE(contains(msg, path("results") + ": cannot create the output directory: ")) << msg;
  EXPECT_FALSE(fs::is_directory(path("results")));
  // A usable directory is created, probed and left empty.
  EXPECT_NO_THROW(prepare_output_dir(path("out/run1")));
  EXPECT_TRUE(fs::is_empty(path("out/run1")));
}

}  // namespace
}  // namespace sg
