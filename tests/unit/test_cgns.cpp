// CGNS writing and reading: a two-block grid with a perturbed interior, patches and connections
// survives a round trip exactly; solution fields are checked through the CGNS mid-level library
// itself; files that stillgrid cannot represent are InputErrors naming the file and zone.
#include <cgnslib.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../support/scratch.hpp"
#include "core/error.hpp"
#include "gridio/cgns_io.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

class Cgns : public testing::ScratchDirTest {
 protected:
};

Vec3 lattice_point(Index3 g) {
  return {0.5 * g.i, 0.4 * g.j + 0.05 * g.i * g.i, 0.3 * g.k};
}

// Block over lattice box [lo, hi]; local direction d runs along lattice axis |axes[d]| - 1
// (reversed when negative). Interior nodes are moved off the lattice by a deterministic amount.
Block lattice_block(const std::string& name, Index3 lo, Index3 hi, std::array<int, 3> axes) {
  Block b{name, {}, {}};
  for (int d = 0; d < 3; ++d) b.cells[d] = hi[std::abs(axes[d]) - 1] - lo[std::abs(axes[d]) - 1];
  b.nodes.resize(std::size_t(b.cells.i + 1) * (b.cells.j + 1) * (b.cells.k + 1));
  for (int k = 0; k <= b.cells.k; ++k)
    for (int j = 0; j <= b.cells.j; ++j)
      for (int i = 0; i <= b.cells.i; ++i) {
        const Index3 p{i, j, k};
        Index3 g;
        for (int d = 0; d < 3; ++d) {
          const int a = std::abs(axes[d]) - 1;
          g[a] = axes[d] > 0 ? lo[a] + p[d] : hi[a] - p[d];
        }
        Vec3 x = lattice_point(g);
        const bool interior =
            i > 0 && j > 0 && k > 0 && i < b.cells.i && j < b.cells.j && k < b.cells.k;
        if (interior)
          x += 0.05 * Vec3{std::sin(7.0 * i + j), std::cos(3.0 * j + k), std::sin(1.0 * k * i)};
        b.node(i, j, k) = x;
      }
  return b;
}

// "wing" (block 0) and "alpha" (block 1, rotated) share wing's imax; the names sort against the
// block order, so the round trip must restore it from the zone ordinals.
Grid sample_grid() {
  Grid g;
  g.blocks.push_back(lattice_block("wing", {0, 0, 0}, {3, 3, 2}, {1, 2, 3}));
  g.blocks.push_back(lattice_block("alpha", {3, 0, 0}, {5, 3, 2}, {2, -1, 3}));
  find_connections(g);
  const std::array<BcType, 3> kinds{BcType::Wall, BcType::Farfield, BcType::Symmetry};
  const std::array<const char*, 3> names{"airfoil", "farfield", "side"};
  int n = 0;
  for (int b = 0; b < 2; ++b)
    for (int s = 0; s < 6; ++s) {
      const Side side = static_cast<Side>(s);
      const bool connected = (b == 0 && side == Side::IMax) || (b == 1 && side == Side::JMax);
      if (connected) continue;
      g.patches.push_back({b, whole_face(g.blocks[b], side), kinds[n % 3], names[n % 3]});
      ++n;
    }
  // Split one face in two so a zone holds two BCs of one family.
  BoundaryPatch& p = g.patches.front();
  BoundaryPatch q = p;
  p.range.end.j = 1;
  q.range.begin.j = 1;
  g.patches.push_back(q);
  validate_topology(g, "sample grid");
  return g;
}

// CGNS keeps BCs and connections per zone, so compare them in (block, range) order.
auto patch_key(const BoundaryPatch& p) {
  return std::tuple(p.block, p.range.begin.i, p.range.begin.j, p.range.begin.k, p.range.end.i,
                    p.range.end.j, p.range.end.k);
}
auto connection_key(const Connection& c) {
  return std::tuple(c.block_a, c.range_a.begin.i, c.range_a.begin.j, c.range_a.begin.k);
}
Grid sorted(Grid g) {
  std::sort(g.patches.begin(), g.patches.end(),
            [](const auto& x, const auto& y) { return patch_key(x) < patch_key(y); });
  std::sort(g.connections.begin(), g.connections.end(),
            [](const auto& x, const auto& y) { return connection_key(x) < connection_key(y); });
  return g;
}

void expect_same(const Grid& original, const Grid& read) {
  const Grid a = sorted(original), b = sorted(read);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (std::size_t n = 0; n < a.blocks.size(); ++n) {
    EXPECT_EQ(a.blocks[n].name, b.blocks[n].name);
    ASSERT_EQ(a.blocks[n].cells, b.blocks[n].cells);
    ASSERT_EQ(a.blocks[n].nodes.size(), b.blocks[n].nodes.size());
    for (std::size_t p = 0; p < a.blocks[n].nodes.size(); ++p)
      for (int d = 0; d < 3; ++d)
        ASSERT_EQ(a.blocks[n].nodes[p][d], b.blocks[n].nodes[p][d])
            << "block " << n << " node " << p;
  }
  ASSERT_EQ(a.patches.size(), b.patches.size());
  for (std::size_t n = 0; n < a.patches.size(); ++n) {
    EXPECT_EQ(a.patches[n].block, b.patches[n].block);
    EXPECT_EQ(a.patches[n].range.begin, b.patches[n].range.begin);
    EXPECT_EQ(a.patches[n].range.end, b.patches[n].range.end);
    EXPECT_EQ(a.patches[n].type, b.patches[n].type);
    EXPECT_EQ(a.patches[n].name, b.patches[n].name);
  }
  ASSERT_EQ(a.connections.size(), b.connections.size());
  for (std::size_t n = 0; n < a.connections.size(); ++n) {
    const Connection &x = a.connections[n], &y = b.connections[n];
    EXPECT_EQ(x.block_a, y.block_a);
    EXPECT_EQ(x.block_b, y.block_b);
    EXPECT_EQ(x.range_a.begin, y.range_a.begin);
    EXPECT_EQ(x.range_a.end, y.range_a.end);
    EXPECT_EQ(x.range_b.begin, y.range_b.begin);
    EXPECT_EQ(x.range_b.end, y.range_b.end);
    EXPECT_EQ(x.transform, y.transform);
    EXPECT_EQ(x.name, y.name);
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

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Zone index of `name` (the library lists zones sorted by name).
int zone_index(int fn, const std::string& name) {
  int n = 0;
  cg_nzones(fn, 1, &n);
  for (int z = 1; z <= n; ++z) {
    char zname[33];
    cgsize_t size[9];
    cg_zone_read(fn, 1, z, zname, size);
    if (name == zname) return z;
  }
  return 0;
}

TEST_F(Cgns, RoundTripIsExact) {
  const Grid g = sample_grid();
  ASSERT_EQ(g.connections.size(), 2u);
  write_cgns(path("g.cgns"), g);
  EXPECT_FALSE(fs::exists(path("g.cgns.tmp")));
  const Grid r = read_cgns(path("g.cgns"));
  expect_same(g, r);
  EXPECT_NO_THROW(validate_topology(r, path("g.cgns")));
}

TEST_F(Cgns, SelfConnectionWithDescendingDonorRange) {
  // A wake-cut-like pair on one block's jmin (geometry not coincident: bookkeeping only).
  Grid g;
  g.blocks.push_back(lattice_block("cgrid", {0, 0, 0}, {10, 3, 2}, {1, 2, 3}));
  Connection c{0, 0, {{0, 0, 0}, {3, 0, 2}}, {{10, 0, 0}, {7, 0, 2}}, {-1, -2, 3}, "wake_lower"};
  Connection r = reverse_connection(c);
  r.name = "wake_upper";
  g.connections = {c, r};
  write_cgns(path("c.cgns"), g);
  const Grid back = read_cgns(path("c.cgns"));
  expect_same(g, back);
  EXPECT_EQ(back.connections[0].range_b.begin, (Index3{10, 0, 0}));
  EXPECT_EQ(back.connections[0].range_b.end, (Index3{7, 0, 2}));
}

TEST_F(Cgns, FileFollowsSids) {
  const Grid g = sample_grid();
  write_cgns(path("g.cgns"), g);
  int fn = 0;
  ASSERT_EQ(cg_open(path("g.cgns").c_str(), CG_MODE_READ, &fn), CG_OK);
  int file_type = 0;
  cg_get_file_type(fn, &file_type);
  EXPECT_EQ(file_type, CG_FILE_HDF5);
  char name[33];
  int cell_dim = 0, phys_dim = 0;
  ASSERT_EQ(cg_base_read(fn, 1, name, &cell_dim, &phys_dim), CG_OK);
  EXPECT_EQ(cell_dim, 3);
  EXPECT_EQ(phys_dim, 3);
  const int z = zone_index(fn, "alpha");
  ASSERT_GT(z, 0);
  cgsize_t size[9];
  ASSERT_EQ(cg_zone_read(fn, 1, z, name, size), CG_OK);
  const Index3 cells = g.blocks[1].cells;
  EXPECT_EQ(size[0], cells.i + 1);
  EXPECT_EQ(size[3], cells.i);
  EXPECT_EQ(size[5], cells.k);
  CGNS_ENUMT(ZoneType_t) type{};
  cg_zone_type(fn, 1, z, &type);
  EXPECT_EQ(type, CGNS_ENUMV(Structured));
  int ordinal = 0;
  ASSERT_EQ(cg_goto(fn, 1, "Zone_t", z, "end"), CG_OK);
  ASSERT_EQ(cg_ordinal_read(&ordinal), CG_OK);
  EXPECT_EQ(ordinal, 2);
  // The first BC of "alpha": its type and its family, which must exist under the base.
  CGNS_ENUMT(BCType_t) bctype{};
  CGNS_ENUMT(PointSetType_t) ptset{};
  CGNS_ENUMT(DataType_t) ntype{};
  cgsize_t npnts = 0, nsize = 0;
  int nindex[3], ndata = 0;
  ASSERT_EQ(
      cg_boco_info(fn, 1, z, 1, name, &bctype, &ptset, &npnts, nindex, &nsize, &ntype, &ndata),
      CG_OK);
  EXPECT_EQ(ptset, CGNS_ENUMV(PointRange));
  const BoundaryPatch& first = *std::find_if(g.patches.begin(), g.patches.end(),
                                             [](const BoundaryPatch& p) { return p.block == 1; });
  EXPECT_EQ(bctype, first.type == BcType::Wall       ? CGNS_ENUMV(BCWallInviscid)
                    : first.type == BcType::Farfield ? CGNS_ENUMV(BCFarfield)
                                                     : CGNS_ENUMV(BCSymmetryPlane));
  char family[33];
  ASSERT_EQ(cg_goto(fn, 1, "Zone_t", z, "ZoneBC_t", 1, "BC_t", 1, "end"), CG_OK);
  ASSERT_EQ(cg_famname_read(family), CG_OK);
  EXPECT_EQ(std::string(family), first.name);
  int nfam = 0;
  cg_nfamilies(fn, 1, &nfam);
  EXPECT_EQ(nfam, 3);
  int n1to1 = 0;
  cg_n1to1(fn, 1, z, &n1to1);
  EXPECT_EQ(n1to1, 1);
  cg_close(fn);
}

TEST_F(Cgns, SolutionFieldsAtCellCentres) {
  const Grid g = sample_grid();
  std::vector<CellField> fields{{"Density", {}}, {"Pressure", {}}};
  for (std::size_t f = 0; f < fields.size(); ++f)
    for (const auto& b : g.blocks) {
      std::vector<double> v(b.cell_count());
      for (std::size_t c = 0; c < v.size(); ++c) v[c] = 1.0 + f + 1e-3 * c + 1.0 / (3 + c);
      fields[f].values.push_back(v);
    }
  write_cgns(path("s.cgns"), g, fields);
  int fn = 0;
  ASSERT_EQ(cg_open(path("s.cgns").c_str(), CG_MODE_READ, &fn), CG_OK);
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    const int z = zone_index(fn, g.blocks[b].name);
    int nsols = 0;
    ASSERT_EQ(cg_nsols(fn, 1, z, &nsols), CG_OK);
    ASSERT_EQ(nsols, 1);
    char solname[33];
    CGNS_ENUMT(GridLocation_t) loc{};
    ASSERT_EQ(cg_sol_info(fn, 1, z, 1, solname, &loc), CG_OK);
    EXPECT_EQ(loc, CGNS_ENUMV(CellCenter));
    int nfields = 0;
    cg_nfields(fn, 1, z, 1, &nfields);
    ASSERT_EQ(nfields, 2);
    const Index3 c = g.blocks[b].cells;
    cgsize_t lo[3] = {1, 1, 1}, hi[3] = {c.i, c.j, c.k};
    for (const auto& f : fields) {
      std::vector<double> v(g.blocks[b].cell_count());
      ASSERT_EQ(
          cg_field_read(fn, 1, z, 1, f.name.c_str(), CGNS_ENUMV(RealDouble), lo, hi, v.data()),
          CG_OK);
      EXPECT_EQ(v, f.values[b]) << f.name << " in " << g.blocks[b].name;
    }
  }
  cg_close(fn);
}

TEST_F(Cgns, UnnamedPatchReadsBackWithItsNodeName) {
  Grid g = sample_grid();
  g.patches.back().name.clear();
  write_cgns(path("g.cgns"), g);
  const Grid r = read_cgns(path("g.cgns"));
  const BoundaryPatch& unnamed = g.patches.back();
  const auto it = std::find_if(r.patches.begin(), r.patches.end(), [&](const BoundaryPatch& p) {
    return patch_key(p) == patch_key(unnamed);
  });
  ASSERT_NE(it, r.patches.end());
  EXPECT_EQ(it->type, BcType::Wall);
  EXPECT_EQ(it->name, "wall");
}

TEST_F(Cgns, BadFilesAreInputErrors) {
  std::ofstream(path("text.cgns")) << "this is not a CGNS file\n";
  std::string msg = error_of([&] { read_cgns(path("text.cgns")); });
  EXPECT_TRUE(contains(msg, path("text.cgns") + ": not a CGNS file")) << msg;
  msg = error_of([&] { read_cgns(path("missing.cgns")); });
  EXPECT_TRUE(contains(msg, path("missing.cgns") + ": no such file")) << msg;
}

// Writes a one-zone file through the mid-level library; `extra` adds to zone 1.
template <class Extra>
void write_raw_file(const std::string& file, CGNS_ENUMT(ZoneType_t) type, Extra&& extra) {
  int fn = 0, base = 0, zone = 0;
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_WRITE, &fn), CG_OK);
  cg_base_write(fn, "Base", 3, 3, &base);
  if (type == CGNS_ENUMV(Structured)) {
    cgsize_t size[9] = {3, 3, 3, 2, 2, 2, 0, 0, 0};
    cg_zone_write(fn, base, "box", size, type, &zone);
    std::vector<double> x(27);
    for (const char* c : {"CoordinateX", "CoordinateY", "CoordinateZ"}) {
      int id = 0;
      for (int n = 0; n < 27; ++n) x[n] = (c[10] == 'X' ? n % 3 : c[10] == 'Y' ? n / 3 % 3 : n / 9);
      cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), c, x.data(), &id);
    }
  } else {
    cgsize_t size[3] = {8, 1, 0};
    cg_zone_write(fn, base, "tets", size, type, &zone);
  }
  extra(fn, base, zone);
  cg_close(fn);
}

TEST_F(Cgns, UnstructuredZoneIsRejected) {
  write_raw_file(path("u.cgns"), CGNS_ENUMV(Unstructured), [](int, int, int) {});
  const std::string msg = error_of([&] { read_cgns(path("u.cgns")); });
  EXPECT_TRUE(contains(msg, path("u.cgns") + ": zone 'tets' is Unstructured")) << msg;
}

TEST_F(Cgns, UnsupportedBcIsRejected) {
  write_raw_file(path("b.cgns"), CGNS_ENUMV(Structured), [](int fn, int base, int zone) {
    cgsize_t r[6] = {1, 1, 1, 1, 3, 3};
    int bc = 0;
    cg_boco_write(fn, base, zone, "tunnel", CGNS_ENUMV(BCTunnelInflow), CGNS_ENUMV(PointRange), 2,
                  r, &bc);
  });
  const std::string msg = error_of([&] { read_cgns(path("b.cgns")); });
  EXPECT_TRUE(contains(msg, path("b.cgns") + ": zone 'box': BC 'tunnel' has type BCTunnelInflow"))
      << msg;
}

TEST_F(Cgns, PointListBcIsRejected) {
  write_raw_file(path("p.cgns"), CGNS_ENUMV(Structured), [](int fn, int base, int zone) {
    cgsize_t pts[6] = {1, 1, 1, 1, 2, 1};
    int bc = 0;
    cg_boco_write(fn, base, zone, "dots", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointList), 2, pts, &bc);
  });
  const std::string msg = error_of([&] { read_cgns(path("p.cgns")); });
  EXPECT_TRUE(contains(msg, path("p.cgns") + ": zone 'box': BC 'dots' uses PointList")) << msg;
}

TEST_F(Cgns, FamilySpecifiedBcAndFaceCentreRange) {
  write_raw_file(path("f.cgns"), CGNS_ENUMV(Structured), [](int fn, int base, int zone) {
    int fam = 0, fambc = 0, bc = 0;
    cg_family_write(fn, base, "outer", &fam);
    cg_fambc_write(fn, base, fam, "FamBC", CGNS_ENUMV(BCOutflowSubsonic), &fambc);
    // kmax as face centres: k is the face index 3, i and j cell indices 1..2.
    cgsize_t r[6] = {1, 1, 3, 2, 2, 3};
    cg_boco_write(fn, base, zone, "top", CGNS_ENUMV(FamilySpecified), CGNS_ENUMV(PointRange), 2, r,
                  &bc);
    cg_boco_gridlocation_write(fn, base, zone, bc, CGNS_ENUMV(KFaceCenter));
    cg_goto(fn, base, "Zone_t", zone, "ZoneBC_t", 1, "BC_t", bc, "end");
    cg_famname_write("outer");
  });
  const Grid g = read_cgns(path("f.cgns"));
  ASSERT_EQ(g.patches.size(), 1u);
  EXPECT_EQ(g.patches[0].type, BcType::Farfield);
  EXPECT_EQ(g.patches[0].name, "outer");
  EXPECT_EQ(g.patches[0].range.begin, (Index3{0, 0, 2}));
  EXPECT_EQ(g.patches[0].range.end, (Index3{2, 2, 2}));
}

TEST_F(Cgns, OneSidedConnectionGetsItsReverse) {
  // The box's imin and imax do not coincide: this checks the bookkeeping only.
  write_raw_file(path("c.cgns"), CGNS_ENUMV(Structured), [](int fn, int base, int zone) {
    cgsize_t r[6] = {1, 1, 1, 1, 3, 3}, d[6] = {3, 1, 1, 3, 3, 3};
    int t[3] = {1, 2, 3}, id = 0;
    cg_1to1_write(fn, base, zone, "periodic", "box", r, d, t, &id);
  });
  const Grid g = read_cgns(path("c.cgns"));
  ASSERT_EQ(g.connections.size(), 2u);
  EXPECT_EQ(g.connections[1].range_a.begin, (Index3{2, 0, 0}));
  EXPECT_EQ(g.connections[1].range_b.begin, (Index3{0, 0, 0}));
  EXPECT_EQ(g.connections[1].name, "periodic");
}

TEST_F(Cgns, FailedWriteLeavesExistingFile) {
  std::ofstream(path("g.cgns")) << "previous contents";
  Grid g = sample_grid();
  g.blocks[1].name = "wing";  // duplicate zone name
  std::string msg = error_of([&] { write_cgns(path("g.cgns"), g); });
  EXPECT_TRUE(contains(msg, path("g.cgns") + ": block 2 name 'wing'")) << msg;
  EXPECT_EQ(read_bytes(path("g.cgns")), "previous contents");

  // The rename onto a non-empty directory fails after the whole file was written.
  fs::create_directories(path("taken.cgns/inside"));
  msg = error_of([&] { write_cgns(path("taken.cgns"), sample_grid()); });
  EXPECT_TRUE(contains(msg, path("taken.cgns"))) << msg;
  EXPECT_TRUE(fs::is_directory(path("taken.cgns")));
  EXPECT_FALSE(fs::exists(path("taken.cgns.tmp")));

  std::vector<CellField> bad{{"Density", {{1.0}, {2.0}}}};
  msg = error_of([&] { write_cgns(path("g.cgns"), sample_grid(), bad); });
  EXPECT_TRUE(contains(msg, "field 'Density' has 1 values in block 'wing', expected 18")) << msg;
  EXPECT_EQ(read_bytes(path("g.cgns")), "previous contents");
}

}  // namespace
}  // namespace sg
