// Plot3D reading and writing: round trips through every format the reader detects (the files the
// writer cannot produce are assembled here byte by byte) and the errors for damaged files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "../support/scratch.hpp"
#include "core/error.hpp"
#include "gridio/plot3d.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

// A per-test scratch directory, removed afterwards (tests may run in parallel).
class Plot3d : public testing::ScratchDirTest {
 protected:
};

// Two blocks of different shapes with coordinates that have no short decimal form.
Grid sample_grid() {
  Grid g;
  const std::array<Index3, 2> cells{{{3, 2, 4}, {2, 5, 1}}};
  for (int b = 0; b < 2; ++b) {
    Block bl{fmt::format("block{}", b + 1), cells[b], {}};
    bl.nodes.resize(std::size_t(cells[b].i + 1) * (cells[b].j + 1) * (cells[b].k + 1));
    for (std::size_t n = 0; n < bl.nodes.size(); ++n) {
      const real t = real(n) + 0.1 * b;
      bl.nodes[n] = {std::sqrt(2.0 + t), -std::cos(t) / 3.0, 1e-7 * std::exp(0.1 * t)};
    }
    g.blocks.push_back(bl);
  }
  return g;
}

void expect_same_nodes(const Grid& a, const Grid& b, real tol = 0) {
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (std::size_t n = 0; n < a.blocks.size(); ++n) {
    EXPECT_EQ(a.blocks[n].name, b.blocks[n].name);
    ASSERT_EQ(a.blocks[n].cells, b.blocks[n].cells);
    ASSERT_EQ(a.blocks[n].nodes.size(), b.blocks[n].nodes.size());
    for (std::size_t p = 0; p < a.blocks[n].nodes.size(); ++p)
      for (int d = 0; d < 3; ++d)
        ASSERT_NEAR(a.blocks[n].nodes[p][d], b.blocks[n].nodes[p][d],
                    tol * std::abs(a.blocks[n].nodes[p][d]))
            << "block " << n << " node " << p << " coordinate " << d;
  }
}

// ---- Byte-level file assembly, little-endian ----

void put_i32(std::string& s, std::int32_t v) {
  const auto u = std::bit_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) s.push_back(char(u >> (8 * k)));
}
void put_f64(std::string& s, double v) {
  const auto u = std::bit_cast<std::uint64_t>(v);
  for (int k = 0; k < 8; ++k) s.push_back(char(u >> (8 * k)));
}
void put_f32(std::string& s, float v) {
  put_i32(s, std::bit_cast<std::int32_t>(v));
}

std::string header_ints(const Grid& g, bool with_count) {
  std::string s;
  if (with_count) put_i32(s, std::int32_t(g.blocks.size()));
  for (const auto& b : g.blocks)
    for (int d = 0; d < 3; ++d) put_i32(s, b.cells[d] + 1);
  return s;
}

// x, y, z of one block (or only coordinate `only`) in the given precision.
std::string coordinates(const Block& b, bool single, int only = -1) {
  std::string s;
  for (int d = 0; d < 3; ++d) {
    if (only >= 0 && d != only) continue;
    for (const auto& p : b.nodes) single ? put_f32(s, float(p[d])) : put_f64(s, p[d]);
  }
  return s;
}

std::string record(const std::string& body) {
  std::string s;
  put_i32(s, std::int32_t(body.size()));
  s += body;
  put_i32(s, std::int32_t(body.size()));
  return s;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Grid float_rounded(Grid g) {
  for (auto& b : g.blocks)
    for (auto& p : b.nodes) p = {real(float(p.x)), real(float(p.y)), real(float(p.z))};
  return g;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// ---- Round trips ----

TEST_F(Plot3d, FortranBinaryRoundTripIsExact) {
  const Grid g = sample_grid();
  write_plot3d(path("g.x"), g);
  const Grid r = read_plot3d(path("g.x"));
  expect_same_nodes(g, r);
  EXPECT_TRUE(r.patches.empty());
  EXPECT_TRUE(r.connections.empty());
  EXPECT_FALSE(fs::exists(path("g.x.tmp")));
  // Fortran layout: 3 records of header and one per block, each framed by its length.
  const std::string bytes = read_bytes(path("g.x"));
  EXPECT_EQ(bytes.size(), 12u + 32u + (24u * 60 + 8) + (24u * 36 + 8));  // 60 and 36 nodes
  EXPECT_EQ(bytes.substr(0, 12), record(header_ints(g, true).substr(0, 4)));
}

TEST_F(Plot3d, AsciiRoundTripIsExact) {
  const Grid g = sample_grid();
  write_plot3d(path("g.xyz"), g, false);
  expect_same_nodes(g, read_plot3d(path("g.xyz")));
}

TEST_F(Plot3d, RawBinaryDouble) {
  const Grid g = sample_grid();
  write_bytes(path("g.x"), header_ints(g, true) + coordinates(g.blocks[0], false) +
                               coordinates(g.blocks[1], false));
  expect_same_nodes(g, read_plot3d(path("g.x")));
}

TEST_F(Plot3d, RawBinaryFloat) {
  const Grid g = sample_grid();
  write_bytes(path("g.x"), header_ints(g, true) + coordinates(g.blocks[0], true) +
                               coordinates(g.blocks[1], true));
  expect_same_nodes(float_rounded(g), read_plot3d(path("g.x")));
}

TEST_F(Plot3d, FortranFloat) {
  const Grid g = sample_grid();
  write_bytes(path("g.x"),
              record(header_ints(g, true).substr(0, 4)) + record(header_ints(g, false)) +
                  record(coordinates(g.blocks[0], true)) + record(coordinates(g.blocks[1], true)));
  expect_same_nodes(float_rounded(g), read_plot3d(path("g.x")));
}

TEST_F(Plot3d, FortranOneRecordPerCoordinate) {
  const Grid g = sample_grid();
  std::string bytes = record(header_ints(g, true).substr(0, 4)) + record(header_ints(g, false));
  for (const auto& b : g.blocks)
    for (int d = 0; d < 3; ++d) bytes += record(coordinates(b, false, d));
  write_bytes(path("g.x"), bytes);
  expect_same_nodes(g, read_plot3d(path("g.x")));
}

TEST_F(Plot3d, FortranSingleBlockWithoutCount) {
  Grid g = sample_grid();
  g.blocks.pop_back();
  write_bytes(path("g.x"), record(header_ints(g, false)) + record(coordinates(g.blocks[0], false)));
  expect_same_nodes(g, read_plot3d(path("g.x")));
}

TEST_F(Plot3d, AsciiWithFortranExponents) {
  write_bytes(path("g.xyz"),
              "1\n 2 2 2\n"
              "0.0D+00 1.0D+00 0 1  0 1 0 1\n"
              "0 0 2.5d-1 2.5E-1 0 0 .25 +0.25\n"
              "0 0 0 0 -1.5 -1.5 -1.5 -1.5\n");
  const Grid g = read_plot3d(path("g.xyz"));
  ASSERT_EQ(g.blocks.size(), 1u);
  EXPECT_EQ(g.blocks[0].name, "block1");
  EXPECT_EQ(g.blocks[0].cells, (Index3{1, 1, 1}));
  EXPECT_EQ(g.blocks[0].node(1, 1, 1).x, 1.0);
  EXPECT_EQ(g.blocks[0].node(1, 1, 1).y, 0.25);
  EXPECT_EQ(g.blocks[0].node(0, 1, 0).y, 0.25);
  EXPECT_EQ(g.blocks[0].node(0, 0, 1).z, -1.5);
}

// ---- Errors ----

TEST_F(Plot3d, MissingFile) {
  const std::string msg = error_of([&] { read_plot3d(path("none.x")); });
  EXPECT_TRUE(contains(msg, path("none.x") + ": no such file")) << msg;
}

TEST_F(Plot3d, TruncatedFortranNamesPathAndBlock) {
  write_plot3d(path("g.x"), sample_grid());
  std::string bytes = read_bytes(path("g.x"));
  bytes.resize(bytes.size() - 100);
  write_bytes(path("cut.x"), bytes);
  const std::string msg = error_of([&] { read_plot3d(path("cut.x")); });
  // Block 2 has 36 nodes: its record held 864 bytes, 100 - 4 (end marker) of them are gone.
  EXPECT_TRUE(contains(
      msg, path("cut.x") + ": block 2: expected 3*36 float64 coordinates, file ends after 96"))
      << msg;
}

TEST_F(Plot3d, TruncatedRawAndAscii) {
  const Grid g = sample_grid();
  write_bytes(path("raw.x"), header_ints(g, true) + coordinates(g.blocks[0], false));
  std::string msg = error_of([&] { read_plot3d(path("raw.x")); });
  EXPECT_TRUE(contains(msg, path("raw.x") + ": block 2: expected 3*36")) << msg;
  EXPECT_TRUE(contains(msg, "file ends after 0")) << msg;

  // The same grid as text, short of its last five numbers.
  write_plot3d(path("g.xyz"), g, false);
  std::istringstream in(read_bytes(path("g.xyz")));
  std::vector<std::string> tokens{std::istream_iterator<std::string>(in), {}};
  tokens.resize(tokens.size() - 5);
  std::string text;
  for (const auto& t : tokens) text += t + "\n";
  write_bytes(path("cut.xyz"), text);
  msg = error_of([&] { read_plot3d(path("cut.xyz")); });
  EXPECT_TRUE(
      contains(msg, path("cut.xyz") + ": block 2: expected 3*36 coordinates, file ends after 103"))
      << msg;
}

TEST_F(Plot3d, WrongRecordSize) {
  const Grid g = sample_grid();
  // The header claims 3x2x4 cells for block 1 but the record holds another block's worth.
  write_bytes(path("g.x"), record(header_ints(g, true).substr(0, 4)) +
                               record(header_ints(g, false)) +
                               record(coordinates(g.blocks[1], false)) +
                               record(coordinates(g.blocks[1], false)));
  const std::string msg = error_of([&] { read_plot3d(path("g.x")); });
  EXPECT_TRUE(contains(msg, path("g.x") + ": block 1: coordinate record of 864 bytes")) << msg;
}

TEST_F(Plot3d, NonPositiveDimensions) {
  write_bytes(path("g.xyz"), "2\n2 2 2\n3 0 2\n");
  const std::string msg = error_of([&] { read_plot3d(path("g.xyz")); });
  EXPECT_TRUE(contains(msg, path("g.xyz") + ": block 2: dimensions 3 x 0 x 2")) << msg;
  std::string raw;
  put_i32(raw, 1);
  put_i32(raw, -4);
  put_i32(raw, 2);
  put_i32(raw, 2);
  write_bytes(path("g.x"), raw);
  EXPECT_TRUE(
      contains(error_of([&] { read_plot3d(path("g.x")); }), "block 1: dimensions -4 x 2 x 2"));
}

TEST_F(Plot3d, TrailingGarbage) {
  const Grid g = sample_grid();
  write_plot3d(path("g.xyz"), g, false);
  write_bytes(path("more.xyz"), read_bytes(path("g.xyz")) + "1.0\n");
  std::string msg = error_of([&] { read_plot3d(path("more.xyz")); });
  EXPECT_TRUE(contains(msg, path("more.xyz") + ": line")) << msg;
  EXPECT_TRUE(contains(msg, "trailing data '1.0'")) << msg;

  write_bytes(path("more.x"), header_ints(g, true) + coordinates(g.blocks[0], false) +
                                  coordinates(g.blocks[1], false) + "junk!!!!");
  msg = error_of([&] { read_plot3d(path("more.x")); });
  EXPECT_TRUE(contains(msg, "8 bytes of trailing data")) << msg;
}

TEST_F(Plot3d, NotANumber) {
  write_bytes(path("g.xyz"), "1\n2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 1 0 0 1 1\n0 0 0 0 1 1 1 1.0.0\n");
  const std::string msg = error_of([&] { read_plot3d(path("g.xyz")); });
  EXPECT_TRUE(contains(msg, path("g.xyz") + ": line 5: '1.0.0' is not a number")) << msg;
}

TEST_F(Plot3d, FailedWriteLeavesNoFile) {
  const std::string target = path("missing_dir/g.x");
  const std::string msg = error_of([&] { write_plot3d(target, sample_grid()); });
  EXPECT_TRUE(contains(msg, target)) << msg;
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(target + ".tmp"));
}

TEST_F(Plot3d, OverwriteReplacesWholeFile) {
  write_bytes(path("g.x"), std::string(100000, 'x'));
  const Grid g = sample_grid();
  write_plot3d(path("g.x"), g);
  expect_same_nodes(g, read_plot3d(path("g.x")));
}

}  // namespace
}  // namespace sg
