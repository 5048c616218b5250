// find_connections and validate_topology on hand-built grids: two boxes sharing a face in several
// relative orientations, a face split between two neighbours, a C-grid wake cut, and the errors
// validate_topology must catch.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "mesh/grid.hpp"

namespace sg {
namespace {

// A smooth, non-affine map of integer lattice points: blocks that share lattice points share
// bit-identical coordinates, and no two distinct face cells coincide.
Vec3 lattice_point(Index3 g) {
  const real x = 0.25 * g.i, y = 0.2 * g.j, z = 0.3 * g.k;
  return {x + 0.02 * std::sin(1.3 * y + 0.7 * z), y + 0.03 * std::sin(0.9 * x), z + 0.01 * x * y};
}

Block make_block(const std::string& name, Index3 cells, const std::function<Vec3(Index3)>& pos) {
  Block b{name, cells, {}};
  b.nodes.resize(std::size_t(cells.i + 1) * (cells.j + 1) * (cells.k + 1));
  for (int k = 0; k <= cells.k; ++k)
    for (int j = 0; j <= cells.j; ++j)
      for (int i = 0; i <= cells.i; ++i) b.node(i, j, k) = pos({i, j, k});
  return b;
}

// A block covering lattice box [lo, hi] whose local direction d runs along lattice axis
// |axes[d]| - 1, reversed when negative: a rotated / mirrored copy of an aligned box.
Block lattice_block(const std::string& name, Index3 lo, Index3 hi, std::array<int, 3> axes) {
  Index3 cells;
  for (int d = 0; d < 3; ++d) {
    const int a = std::abs(axes[d]) - 1;
    cells[d] = hi[a] - lo[a];
  }
  return make_block(name, cells, [=](Index3 p) {
    Index3 g;
    for (int d = 0; d < 3; ++d) {
      const int a = std::abs(axes[d]) - 1;
      g[a] = axes[d] > 0 ? lo[a] + p[d] : hi[a] - p[d];
    }
    return lattice_point(g);
  });
}

// Covers every face of every block not yet covered by a connection with a far-field patch.
void patch_free_faces(Grid& g) {
  for (int b = 0; b < int(g.blocks.size()); ++b)
    for (int s = 0; s < 6; ++s) {
      const FaceRange whole = whole_face(g.blocks[b], static_cast<Side>(s));
      bool connected = false;
      for (const auto& c : g.connections)
        connected |= c.block_a == b && c.range_a.side(g.blocks[b]) == static_cast<Side>(s);
      if (!connected) g.patches.push_back({b, whole, BcType::Farfield, "farfield"});
    }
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

// Inverse of a signed permutation in the CGNS transform convention.
std::array<int, 3> inverse(std::array<int, 3> t) {
  std::array<int, 3> r{};
  for (int d = 0; d < 3; ++d) r[std::abs(t[d]) - 1] = (t[d] > 0 ? 1 : -1) * (d + 1);
  return r;
}

Grid two_boxes(std::array<int, 3> axes_b) {
  Grid g;
  g.blocks.push_back(lattice_block("left", {0, 0, 0}, {3, 4, 5}, {1, 2, 3}));
  g.blocks.push_back(lattice_block("right", {3, 0, 0}, {5, 4, 5}, axes_b));
  return g;
}

class TwoBoxes : public ::testing::TestWithParam<std::array<int, 3>> {};

TEST_P(TwoBoxes, SharedFaceFoundInEveryOrientation) {
  const auto axes = GetParam();
  Grid g = two_boxes(axes);
  find_connections(g);
  ASSERT_EQ(g.connections.size(), 2u);
  const Connection& c = g.connections[0];
  EXPECT_EQ(c.block_a, 0);
  EXPECT_EQ(c.block_b, 1);
  EXPECT_EQ(c.range_a.begin, (Index3{3, 0, 0}));
  EXPECT_EQ(c.range_a.end, (Index3{3, 4, 5}));
  // "left" is the lattice itself, so its index directions map by the inverse of right's axes.
  EXPECT_EQ(c.transform, inverse(axes));
  for (int k = 0; k <= 5; ++k)
    for (int j = 0; j <= 4; ++j) {
      const Index3 b = map_node(c, {3, j, k});
      EXPECT_EQ(norm(g.blocks[1].node(b.i, b.j, b.k) - g.blocks[0].node(3, j, k)), 0.0);
    }
  const Connection& r = g.connections[1];
  EXPECT_EQ(r.block_a, 1);
  EXPECT_EQ(r.block_b, 0);
  EXPECT_EQ(r.transform, axes);
  EXPECT_NE(c.name, r.name);
  patch_free_faces(g);
  EXPECT_NO_THROW(validate_topology(g, "two boxes"));
}

INSTANTIATE_TEST_SUITE_P(Orientations, TwoBoxes,
                         ::testing::Values(std::array{1, 2, 3}, std::array{-1, -2, 3},
                                           std::array{2, 1, -3}, std::array{-2, 3, -1},
                                           std::array{3, -1, 2}, std::array{1, -3, 2},
                                           std::array{-3, -2, -1}));

TEST(FindConnections, FaceSplitBetweenTwoNeighbours) {
  Grid g;
  g.blocks.push_back(lattice_block("a", {0, 0, 0}, {2, 4, 2}, {1, 2, 3}));
  g.blocks.push_back(lattice_block("b", {2, 0, 0}, {4, 1, 2}, {1, 2, 3}));
  g.blocks.push_back(lattice_block("c", {2, 1, 0}, {4, 4, 2}, {2, -1, 3}));
  find_connections(g);
  ASSERT_EQ(g.connections.size(), 6u);  // a-b, a-c and b-c (b's jmax against c), both sides
  int from_a = 0;
  for (const auto& c : g.connections) {
    if (c.block_a != 0) continue;
    ++from_a;
    EXPECT_EQ(c.range_a.begin.i, 2);
    EXPECT_EQ(c.range_a.end.i, 2);
    const int jlo = std::min(c.range_a.begin.j, c.range_a.end.j);
    const int jhi = std::max(c.range_a.begin.j, c.range_a.end.j);
    EXPECT_EQ(jhi - jlo, c.block_b == 1 ? 1 : 3);
  }
  EXPECT_EQ(from_a, 2);
  patch_free_faces(g);
  EXPECT_NO_THROW(validate_topology(g, "split face"));
}

TEST(FindConnections, LeavesPatchedFacesAlone) {
  Grid g = two_boxes({1, 2, 3});
  g.patches.push_back({0, whole_face(g.blocks[0], Side::IMax), BcType::Wall, "plate"});
  find_connections(g);
  ASSERT_EQ(g.connections.size(), 0u);
}

TEST(FindConnections, RunTwiceAddsNothing) {
  Grid g = two_boxes({2, 1, -3});
  find_connections(g);
  find_connections(g);
  EXPECT_EQ(g.connections.size(), 2u);
}

// A C-grid-like block: jmin runs along the lower wake (i = 0..3), around an "airfoil"
// (i = 3..7) and back along the upper wake (i = 7..10), so jmin nodes i and 10 - i coincide for
// i <= 3.
Block c_grid_block() {
  const std::array<Vec3, 11> base{{{2.5, 0, 0},
                                   {2.0, 0, 0},
                                   {1.5, 0, 0},
                                   {1.0, 0, 0},
                                   {0.5, -0.1, 0},
                                   {0.0, 0, 0},
                                   {0.5, 0.1, 0},
                                   {1.0, 0, 0},
                                   {1.5, 0, 0},
                                   {2.0, 0, 0},
                                   {2.5, 0, 0}}};
  auto normal = [](int i) -> Vec3 {
    if (i == 5) return {-1, 0, 0};
    return {0, i < 5 ? -1.0 : 1.0, 0};
  };
  return make_block("cgrid", {10, 3, 2}, [&](Index3 p) {
    return base[p.i] + (0.3 * p.j * (1 + 0.1 * p.i)) * normal(p.i) + Vec3{0, 0, 0.5 * p.k};
  });
}

Grid c_grid() {
  Grid g;
  g.blocks.push_back(c_grid_block());
  const Block& b = g.blocks[0];
  g.patches.push_back({0, {{3, 0, 0}, {7, 0, 2}}, BcType::Wall, "airfoil"});
  g.patches.push_back({0, whole_face(b, Side::JMax), BcType::Farfield, "farfield"});
  g.patches.push_back({0, whole_face(b, Side::IMin), BcType::Farfield, "farfield"});
  g.patches.push_back({0, whole_face(b, Side::IMax), BcType::Farfield, "farfield"});
  g.patches.push_back({0, whole_face(b, Side::KMin), BcType::Symmetry, "side"});
  g.patches.push_back({0, whole_face(b, Side::KMax), BcType::Symmetry, "side"});
  return g;
}

TEST(FindConnections, CGridWakeCut) {
  Grid g = c_grid();
  find_connections(g);
  ASSERT_EQ(g.connections.size(), 2u);
  const Connection &c = g.connections[0], &r = g.connections[1];
  EXPECT_EQ(c.block_a, 0);
  EXPECT_EQ(c.block_b, 0);
  EXPECT_EQ(c.range_a.begin, (Index3{0, 0, 0}));
  EXPECT_EQ(c.range_a.end, (Index3{3, 0, 2}));
  EXPECT_EQ(c.range_b.begin, (Index3{10, 0, 0}));
  EXPECT_EQ(c.range_b.end, (Index3{7, 0, 2}));
  EXPECT_EQ(c.transform, (std::array{-1, -2, 3}));
  EXPECT_EQ(r.range_a.begin, (Index3{7, 0, 0}));
  EXPECT_EQ(r.range_a.end, (Index3{10, 0, 2}));
  EXPECT_EQ(r.range_b.begin, (Index3{3, 0, 0}));
  EXPECT_EQ(r.transform, (std::array{-1, -2, 3}));
  EXPECT_NO_THROW(validate_topology(g, "c-grid"));
}

TEST(ConnectionMaps, ReverseOfReverseIsTheConnection) {
  Connection c{0, 1, {{3, 0, 0}, {3, 4, 5}}, {{0, 4, 5}, {0, 0, 0}}, {-1, -2, 3}, "x"};
  c.transform = {1, -2, -3};
  c.range_b = {{0, 4, 5}, {0, 0, 0}};
  const Connection r = reverse_connection(c);
  EXPECT_EQ(r.range_a.begin, (Index3{0, 0, 0}));
  EXPECT_EQ(r.range_b.begin, (Index3{3, 4, 5}));
  EXPECT_EQ(map_node(r, map_node(c, {3, 1, 2})), (Index3{3, 1, 2}));
  const Connection rr = reverse_connection(r);
  EXPECT_EQ(rr.transform, c.transform);
  EXPECT_EQ(rr.range_a.begin, c.range_a.begin);
  EXPECT_EQ(rr.range_b.begin, c.range_b.begin);
}

// ---- validate_topology errors ----------------------------------------------------------------

Grid valid_two_boxes() {
  Grid g = two_boxes({-2, 3, -1});
  find_connections(g);
  patch_free_faces(g);
  return g;
}

TEST(ValidateTopology, UncoveredFace) {
  Grid g = valid_two_boxes();
  std::erase_if(g.patches, [&](const BoundaryPatch& p) {
    return p.block == 0 && p.range.side(g.blocks[0]) == Side::JMax;
  });
  const std::string msg = error_of([&] { validate_topology(g, "grid.cgns"); });
  EXPECT_TRUE(contains(msg, "grid.cgns")) << msg;
  EXPECT_TRUE(contains(msg, "block 'left' face jmax")) << msg;
  EXPECT_TRUE(contains(msg, "not covered")) << msg;
  EXPECT_TRUE(contains(msg, "(0,3,0)")) << msg;
}

TEST(ValidateTopology, DoubleCoveredFace) {
  Grid g = valid_two_boxes();
  g.patches.push_back({0, {{0, 4, 1}, {2, 4, 3}}, BcType::Wall, "extra"});
  const std::string msg = error_of([&] { validate_topology(g, "grid.cgns"); });
  EXPECT_TRUE(contains(msg, "block 'left' face jmax")) << msg;
  EXPECT_TRUE(contains(msg, "patch 'extra'")) << msg;
  EXPECT_TRUE(contains(msg, "(0,3,1)")) << msg;
}

TEST(ValidateTopology, PatchOverlappingConnection) {
  Grid g = valid_two_boxes();
  g.patches.push_back({0, {{3, 1, 1}, {3, 2, 2}}, BcType::Wall, "bump"});
  const std::string msg = error_of([&] { validate_topology(g, "grid.cgns"); });
  EXPECT_TRUE(contains(msg, "face imax")) << msg;
  EXPECT_TRUE(contains(msg, "connection")) << msg;
}

TEST(ValidateTopology, MovedNode) {
  Grid g = valid_two_boxes();
  g.blocks[0].node(3, 2, 4).y += 0.05;
  const std::string msg = error_of([&] { validate_topology(g, "grid.cgns"); });
  EXPECT_TRUE(contains(msg, "block 'left' imax -> block 'right'")) << msg;
  EXPECT_TRUE(contains(msg, "node (3,2,4) of block 'left'")) << msg;
  EXPECT_TRUE(contains(msg, "0.05 apart")) << msg;
}

TEST(ValidateTopology, MissingReverse) {
  Grid g = valid_two_boxes();
  const std::string name = g.connections[1].name;
  g.connections.erase(g.connections.begin());
  const std::string msg = error_of([&] { validate_topology(g, "grid.cgns"); });
  EXPECT_TRUE(contains(msg, "connection '" + name + "'")) << msg;
  EXPECT_TRUE(contains(msg, "no reverse")) << msg;
}

TEST(ValidateTopology, BadTransforms) {
  Grid g = valid_two_boxes();
  g.connections[0].transform = {1, 1, 3};
  EXPECT_TRUE(contains(error_of([&] { validate_topology(g, "s"); }), "signed permutation"));
  g = valid_two_boxes();
  g.connections[0].transform[0] = -g.connections[0].transform[0];  // normal of imax is i
  EXPECT_TRUE(contains(error_of([&] { validate_topology(g, "s"); }), "face normal"));
}

TEST(ValidateTopology, RangeOffTheBlock) {
  Grid g = valid_two_boxes();
  g.patches[0].range.end.j = 9;
  const std::string msg = error_of([&] { validate_topology(g, "case.toml"); });
  EXPECT_TRUE(contains(msg, "case.toml: block 'left' patch 'farfield'")) << msg;
  EXPECT_TRUE(contains(msg, "outside the block")) << msg;
  g = valid_two_boxes();
  g.patches[0].range = {{1, 1, 1}, {1, 3, 3}};
  EXPECT_TRUE(contains(error_of([&] { validate_topology(g, "s"); }), "not on a face"));
}

TEST(ValidateTopology, CGridWakeMismatch) {
  Grid g = c_grid();
  find_connections(g);
  g.blocks[0].node(1, 0, 1).x += 0.01;  // lower wake only: no longer coincident with upper
  const std::string msg = error_of([&] { validate_topology(g, "naca.cgns"); });
  EXPECT_TRUE(contains(msg, "block 'cgrid' jmin -> block 'cgrid' jmin")) << msg;
}

}  // namespace
}  // namespace sg
