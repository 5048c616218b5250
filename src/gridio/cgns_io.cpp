#include "gridio/cgns_io.hpp"

#include <cgnslib.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include "core/error.hpp"
#include "gridio/file_util.hpp"

namespace sg {
namespace {

constexpr std::size_t kMaxName = 32;  // CGNS node names

// Throws InputError naming the file and the step, with the library's own message.
void check(int ier, const std::string& path, const std::string& what) {
  if (ier != CG_OK) input_error("{}: {}: {}", path, what, cg_get_error());
}

// HDF5 closes the files left open at exit from an atexit handler. A file whose close failed
// (a full disk, a file-size limit) stays open inside HDF5, and that handler then crashes (HDF5
// 1.10): stillgrid would end in a segmentation fault after its error message. Every file is
// closed by CgFile, so the handler is not needed; this must come before any other HDF5 call.
void no_hdf5_atexit() {
  static const bool done = (H5dont_atexit(), true);
  (void)done;
}

// An open CGNS file, closed on every exit path.
class CgFile {
 public:
  CgFile(const std::string& file, int mode, const std::string& path) {
    no_hdf5_atexit();
    if (mode == CG_MODE_WRITE) check(cg_set_file_type(CG_FILE_HDF5), path, "selecting HDF5");
    check(cg_open(file.c_str(), mode, &fn_), path,
          mode == CG_MODE_WRITE ? "cannot create " + file : std::string("cannot open as CGNS"));
  }
  CgFile(const CgFile&) = delete;
  CgFile& operator=(const CgFile&) = delete;
  ~CgFile() {
    if (fn_ >= 0) cg_close(fn_);
  }
  int fn() const { return fn_; }
  void close(const std::string& path) {
    const int ier = cg_close(fn_);
    fn_ = -1;
    check(ier, path, "closing (a full disk, or a file-size limit, ulimit -f?)");
  }

 private:
  int fn_ = -1;
};

bool valid_name(const std::string& s) {
  return !s.empty() && s.size() <= kMaxName && s.find('/') == std::string::npos;
}

// A node name from `wanted` (with '/' replaced, cut to 32 characters, `fallback` when empty),
// suffixed _2, _3, ... when a sibling node already has it.
std::string unique_name(std::string wanted, const char* fallback, std::set<std::string>& used) {
  std::replace(wanted.begin(), wanted.end(), '/', '_');
  const std::string base = wanted.empty() ? fallback : wanted.substr(0, kMaxName);
  std::string name = base;
  for (int n = 2; used.count(name); ++n) {
    const std::string suffix = fmt::format("_{}", n);
    name = base.substr(0, kMaxName - suffix.size()) + suffix;
  }
  used.insert(name);
  return name;
}

// ---- Writing ---------------------------------------------------------------------------------

CGNS_ENUMT(BCType_t) cgns_bc(BcType t) {
  switch (t) {
    case BcType::Wall:
      return CGNS_ENUMV(BCWallInviscid);
    case BcType::Farfield:
      return CGNS_ENUMV(BCFarfield);
    case BcType::Symmetry:
      return CGNS_ENUMV(BCSymmetryPlane);
  }
  return CGNS_ENUMV(BCTypeNull);
}

// CGNS point ranges are 1-based: begin then end.
void to_cgns(const FaceRange& r, cgsize_t out[6]) {
  for (int d = 0; d < 3; ++d) {
    out[d] = r.begin[d] + 1;
    out[3 + d] = r.end[d] + 1;
  }
}

void check_writable(const std::string& path, const Grid& g, const std::vector<CellField>& fields) {
  std::set<std::string> zones;
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    const std::string& name = g.blocks[b].name;
    if (!valid_name(name) || !zones.insert(name).second)
      input_error(
          "{}: block {} name '{}' cannot be a CGNS zone name (expected 1-32 characters, "
          "no '/', unique)",
          path, b + 1, name);
  }
  for (const auto& p : g.patches) {
    if (!p.name.empty() && !valid_name(p.name))
      input_error(
          "{}: patch name '{}' cannot be a CGNS family name (expected 1-32 characters, "
          "no '/')",
          path, p.name);
    // Families and zones are children of the same base node.
    if (zones.count(p.name))
      input_error(
          "{}: patch name '{}' is also a block name; CGNS keeps families and zones in one "
          "namespace, expected distinct names",
          path, p.name);
  }
  for (const auto& f : fields) {
    if (!valid_name(f.name))
      input_error("{}: field name '{}' is not a valid CGNS name", path, f.name);
    if (f.values.size() != g.blocks.size())
      input_error("{}: field '{}' has values for {} blocks, expected {}", path, f.name,
                  f.values.size(), g.blocks.size());
    for (std::size_t b = 0; b < g.blocks.size(); ++b)
      if (long(f.values[b].size()) != g.blocks[b].cell_count())
        input_error("{}: field '{}' has {} values in block '{}', expected {} (one per cell)", path,
                    f.name, f.values[b].size(), g.blocks[b].name, g.blocks[b].cell_count());
  }
}

// The SIDS data class of the array at the current node (cg_goto): the base's
// NormalizedByUnknownDimensional (solver units) with the dimensional exponents (mass, length,
// time) of the quantities stillgrid writes; the Mach number and the pressure coefficient are
// nondimensional parameters. Other names keep the base's class.
void data_class(const std::string& name, const std::string& path, const std::string& what) {
  if (name == "Mach" || name == "CoefPressure") {
    check(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)), path, what);
    return;
  }
  static const std::map<std::string, std::array<float, 5>> exponents = {
      {"CoordinateX", {0, 1, 0, 0, 0}}, {"CoordinateY", {0, 1, 0, 0, 0}},
      {"CoordinateZ", {0, 1, 0, 0, 0}}, {"Density", {1, -3, 0, 0, 0}},
      {"VelocityX", {0, 1, -1, 0, 0}},  {"VelocityY", {0, 1, -1, 0, 0}},
      {"VelocityZ", {0, 1, -1, 0, 0}},  {"Pressure", {1, -1, -2, 0, 0}}};
  const auto e = exponents.find(name);
  if (e != exponents.end())
    check(cg_exponents_write(CGNS_ENUMV(RealSingle), e->second.data()), path, what);
}

struct Writer {
  const std::string& path;  // for messages; the data go to the temporary file
  const Grid& g;
  int fn = 0, base = 0;

  void families() const {
    std::map<std::string, std::optional<BcType>> kinds;  // nullopt: used with several kinds
    for (const auto& p : g.patches) {
      if (p.name.empty()) continue;
      auto [it, fresh] = kinds.emplace(p.name, p.type);
      if (!fresh && it->second != p.type) it->second.reset();
    }
    for (const auto& [name, kind] : kinds) {
      int fam = 0, fambc = 0;
      check(cg_family_write(fn, base, name.c_str(), &fam), path, "writing family " + name);
      if (kind)
        check(cg_fambc_write(fn, base, fam, "FamBC", cgns_bc(*kind), &fambc), path,
              "writing family BC " + name);
    }
  }

  int zone(int b) const {
    const Block& bl = g.blocks[b];
    cgsize_t size[9] = {bl.cells.i + 1,
                        bl.cells.j + 1,
                        bl.cells.k + 1,
                        bl.cells.i,
                        bl.cells.j,
                        bl.cells.k,
                        0,
                        0,
                        0};
    int z = 0;
    const std::string what = "writing zone " + bl.name;
    check(cg_zone_write(fn, base, bl.name.c_str(), size, CGNS_ENUMV(Structured), &z), path, what);
    // Readers list zones sorted by name; the ordinal keeps the block order.
    check(cg_goto(fn, base, "Zone_t", z, "end"), path, what);
    check(cg_ordinal_write(b + 1), path, what);
    static const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    std::vector<double> c(bl.nodes.size());
    for (int d = 0; d < 3; ++d) {
      for (std::size_t n = 0; n < c.size(); ++n) c[n] = bl.nodes[n][d];
      int id = 0;
      check(cg_coord_write(fn, base, z, CGNS_ENUMV(RealDouble), names[d], c.data(), &id), path,
            what);
      check(cg_goto(fn, base, "Zone_t", z, "GridCoordinates_t", 1, "DataArray_t", id, "end"), path,
            what);
      data_class(names[d], path, what);
    }
    return z;
  }

  void bcs(int b, int z) const {
    std::set<std::string> used;
    for (const auto& p : g.patches) {
      if (p.block != b) continue;
      const std::string name = unique_name(p.name, bc_name(p.type), used);
      const std::string what = fmt::format("writing BC {} of zone {}", name, g.blocks[b].name);
      cgsize_t pnts[6];
      to_cgns(p.range, pnts);
      int bc = 0;
      check(cg_boco_write(fn, base, z, name.c_str(), cgns_bc(p.type), CGNS_ENUMV(PointRange), 2,
                          pnts, &bc),
            path, what);
      if (p.name.empty()) continue;
      check(cg_goto(fn, base, "Zone_t", z, "ZoneBC_t", 1, "BC_t", bc, "end"), path, what);
      check(cg_famname_write(p.name.c_str()), path, what);
    }
  }

  void connections(int b, int z) const {
    std::set<std::string> used;
    for (const auto& c : g.connections) {
      if (c.block_a != b) continue;
      const std::string name = unique_name(c.name, "Connection", used);
      cgsize_t range[6], donor[6];
      to_cgns(c.range_a, range);
      to_cgns(c.range_b, donor);
      int transform[3] = {c.transform[0], c.transform[1], c.transform[2]}, id = 0;
      check(cg_1to1_write(fn, base, z, name.c_str(), g.blocks[c.block_b].name.c_str(), range, donor,
                          transform, &id),
            path, fmt::format("writing connection {} of zone {}", name, g.blocks[b].name));
    }
  }

  void solution(int b, int z, const std::vector<CellField>& fields) const {
    if (fields.empty()) return;
    const std::string what = "writing the solution of zone " + g.blocks[b].name;
    int sol = 0;
    check(cg_sol_write(fn, base, z, "FlowSolution", CGNS_ENUMV(CellCenter), &sol), path, what);
    for (const auto& f : fields) {
      int id = 0;
      check(cg_field_write(fn, base, z, sol, CGNS_ENUMV(RealDouble), f.name.c_str(),
                           f.values[b].data(), &id),
            path, what);
      check(cg_goto(fn, base, "Zone_t", z, "FlowSolution_t", sol, "DataArray_t", id, "end"), path,
            what);
      data_class(f.name, path, what);
    }
  }
};

// ---- Reading ---------------------------------------------------------------------------------

std::optional<BcType> sg_bc(CGNS_ENUMT(BCType_t) t) {
  switch (t) {
    case CGNS_ENUMV(BCWall):
    case CGNS_ENUMV(BCWallInviscid):
    case CGNS_ENUMV(BCWallViscous):
    case CGNS_ENUMV(BCWallViscousHeatFlux):
    case CGNS_ENUMV(BCWallViscousIsothermal):
      return BcType::Wall;
    case CGNS_ENUMV(BCFarfield):
    case CGNS_ENUMV(BCInflow):
    case CGNS_ENUMV(BCInflowSubsonic):
    case CGNS_ENUMV(BCInflowSupersonic):
    case CGNS_ENUMV(BCOutflow):
    case CGNS_ENUMV(BCOutflowSubsonic):
    case CGNS_ENUMV(BCOutflowSupersonic):
    case CGNS_ENUMV(BCExtrapolate):
      return BcType::Farfield;
    case CGNS_ENUMV(BCSymmetryPlane):
      return BcType::Symmetry;
    default:
      return std::nullopt;
  }
}

FaceRange from_cgns(const cgsize_t r[6]) {
  FaceRange f;
  for (int d = 0; d < 3; ++d) {
    f.begin[d] = int(r[d]) - 1;
    f.end[d] = int(r[3 + d]) - 1;
  }
  return f;
}

std::string str(const cgsize_t r[6]) {
  return fmt::format("({},{},{})-({},{},{})", r[0], r[1], r[2], r[3], r[4], r[5]);
}

// A point range as stored must index the zone's nodes (1 .. cells + 1 per direction); it is
// checked before any arithmetic on it, since the file may hold any int (INT_MIN - 1 overflows).
void check_inside(const std::string& path, const Block& b, const cgsize_t r[6],
                  const std::string& what) {
  for (int d = 0; d < 3; ++d)
    for (const cgsize_t v : {r[d], r[3 + d]})
      if (v < 1 || v > cgsize_t(b.cells[d]) + 1)
        input_error(
            "{}: zone '{}': {} range {} lies outside the zone (nodes 1..{} x 1..{} x "
            "1..{})",
            path, b.name, what, str(r), b.cells.i + 1, b.cells.j + 1, b.cells.k + 1);
}

bool on_a_face(const Block& b, const FaceRange& r) {
  int fixed = 0;
  for (int d = 0; d < 3; ++d) {
    const int lo = std::min(r.begin[d], r.end[d]), hi = std::max(r.begin[d], r.end[d]);
    if (lo < 0 || hi > b.cells[d]) return false;
    if (lo == hi) fixed += lo == 0 || lo == b.cells[d] ? 1 : 2;
  }
  return fixed == 1;
}

struct Reader {
  Reader(const std::string& p, int f) : path(p), fn(f) {}

  const std::string& path;
  int fn = 0, base = 1;
  Grid g;
  std::vector<int> block_of_zone;  // CGNS zone index - 1 -> block
  std::map<std::string, int> block_by_name;
  std::map<std::string, CGNS_ENUMT(BCType_t)> family_bc;

  void read_base() {
    int nbases = 0;
    check(cg_nbases(fn, &nbases), path, "reading bases");
    if (nbases < 1) input_error("{}: no CGNS base", path);
    char name[kMaxName + 1];
    int cell_dim = 0, phys_dim = 0;
    check(cg_base_read(fn, base, name, &cell_dim, &phys_dim), path, "reading the base");
    if (cell_dim != 3 || phys_dim != 3)
      input_error("{}: base '{}' has cell dimension {} and physical dimension {}, expected 3 and 3",
                  path, name, cell_dim, phys_dim);
  }

  void read_families() {
    int n = 0;
    check(cg_nfamilies(fn, base, &n), path, "reading families");
    for (int f = 1; f <= n; ++f) {
      char name[kMaxName + 1], bcname[kMaxName + 1];
      int nbc = 0, ngeo = 0;
      check(cg_family_read(fn, base, f, name, &nbc, &ngeo), path, "reading families");
      CGNS_ENUMT(BCType_t) t{};
      if (nbc > 0 && cg_fambc_read(fn, base, f, 1, bcname, &t) == CG_OK) family_bc[name] = t;
    }
  }

  Block read_zone(int z, int& ordinal) const {
    char name[kMaxName + 1];
    CGNS_ENUMT(ZoneType_t) type{};
    check(cg_zone_type(fn, base, z, &type), path, fmt::format("reading zone {}", z));
    cgsize_t size[9];
    check(cg_zone_read(fn, base, z, name, size), path, fmt::format("reading zone {}", z));
    if (type != CGNS_ENUMV(Structured))
      input_error("{}: zone '{}' is {}, expected Structured", path, name, ZoneTypeName[type]);
    Block b{name, {int(size[3]), int(size[4]), int(size[5])}, {}};
    if (b.cells.i < 1 || b.cells.j < 1 || b.cells.k < 1)
      input_error("{}: zone '{}' has {} x {} x {} cells, expected at least one per direction", path,
                  name, b.cells.i, b.cells.j, b.cells.k);
    b.nodes.resize(std::size_t(size[0]) * size[1] * size[2]);
    static const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    cgsize_t lo[3] = {1, 1, 1}, hi[3] = {size[0], size[1], size[2]};
    std::vector<double> c(b.nodes.size());
    for (int d = 0; d < 3; ++d) {
      check(cg_coord_read(fn, base, z, names[d], CGNS_ENUMV(RealDouble), lo, hi, c.data()), path,
            fmt::format("zone '{}': reading {}", name, names[d]));
      for (std::size_t n = 0; n < c.size(); ++n) b.nodes[n][d] = c[n];
    }
    ordinal = 0;
    if (cg_goto(fn, base, "Zone_t", z, "end") == CG_OK && cg_ordinal_read(&ordinal) != CG_OK)
      ordinal = 0;
    return b;
  }

  // Blocks in Ordinal order when every zone has a distinct one, else in the file's order.
  void read_zones() {
    int nzones = 0;
    check(cg_nzones(fn, base, &nzones), path, "reading zones");
    if (nzones < 1) input_error("{}: no zones in the first base", path);
    std::vector<Block> blocks;
    std::vector<int> ordinals;
    for (int z = 1; z <= nzones; ++z) {
      int ord = 0;
      blocks.push_back(read_zone(z, ord));
      ordinals.push_back(ord);
    }
    std::vector<int> order(nzones);
    std::iota(order.begin(), order.end(), 0);
    const std::set<int> distinct(ordinals.begin(), ordinals.end());
    if (distinct.size() == ordinals.size() && !distinct.count(0))
      std::sort(order.begin(), order.end(),
                [&](int a, int b) { return ordinals[a] < ordinals[b]; });
    block_of_zone.assign(nzones, 0);
    for (int n = 0; n < nzones; ++n) {
      block_of_zone[order[n]] = n;
      block_by_name[blocks[order[n]].name] = n;
      g.blocks.push_back(std::move(blocks[order[n]]));
    }
  }

  // Vertex ranges as they are; I/J/K face-centre ranges hold cell indices along the face.
  void to_vertex_range(CGNS_ENUMT(GridLocation_t) loc, cgsize_t r[6], const std::string& zone,
                       const char* bc) const {
    int dir = -1;
    switch (loc) {
      case CGNS_ENUMV(Vertex):
        return;
      case CGNS_ENUMV(IFaceCenter):
        dir = 0;
        break;
      case CGNS_ENUMV(JFaceCenter):
        dir = 1;
        break;
      case CGNS_ENUMV(KFaceCenter):
        dir = 2;
        break;
      default:
        input_error("{}: zone '{}': BC '{}' is given at {}, expected Vertex or I/J/KFaceCenter",
                    path, zone, bc, GridLocationName[loc]);
    }
    for (int d = 0; d < 3; ++d) {
      if (d == dir) continue;
      const cgsize_t lo = std::min(r[d], r[3 + d]), hi = std::max(r[d], r[3 + d]);
      r[d] = lo;
      r[3 + d] = hi + 1;  // the far node of the last cell
    }
  }

  BcType bc_kind(CGNS_ENUMT(BCType_t) t, const std::string& family, const std::string& zone,
                 const char* bc) const {
    if (t == CGNS_ENUMV(FamilySpecified)) {
      const auto it = family_bc.find(family);
      if (it == family_bc.end())
        input_error("{}: zone '{}': BC '{}' is FamilySpecified, but family '{}' has no FamilyBC",
                    path, zone, bc, family);
      t = it->second;
    }
    const auto kind = sg_bc(t);
    if (!kind)
      input_error(
          "{}: zone '{}': BC '{}' has type {}, expected a wall, far-field (farfield, "
          "inflow, outflow, extrapolate) or symmetry-plane type",
          path, zone, bc, BCTypeName[t]);
    return *kind;
  }

  void read_bcs(int z) {
    const Block& b = g.blocks[block_of_zone[z - 1]];
    int n = 0;
    check(cg_nbocos(fn, base, z, &n), path, fmt::format("zone '{}': reading BCs", b.name));
    for (int bc = 1; bc <= n; ++bc) {
      char name[kMaxName + 1];
      CGNS_ENUMT(BCType_t) type{};
      CGNS_ENUMT(PointSetType_t) ptset{};
      CGNS_ENUMT(DataType_t) normal_type{};
      CGNS_ENUMT(GridLocation_t) loc{};
      cgsize_t npnts = 0, normal_size = 0, pnts[6];
      int normal_index[3], ndataset = 0;
      const std::string what = fmt::format("zone '{}': reading BC {}", b.name, bc);
      check(cg_boco_info(fn, base, z, bc, name, &type, &ptset, &npnts, normal_index, &normal_size,
                         &normal_type, &ndataset),
            path, what);
      if (ptset != CGNS_ENUMV(PointRange) || npnts != 2)
        input_error(
            "{}: zone '{}': BC '{}' uses {}, expected a PointRange (point lists are not "
            "supported)",
            path, b.name, name, PointSetTypeName[ptset]);
      check(cg_boco_read(fn, base, z, bc, pnts, nullptr), path, what);
      check_inside(path, b, pnts, fmt::format("BC '{}'", name));
      check(cg_boco_gridlocation_read(fn, base, z, bc, &loc), path, what);
      to_vertex_range(loc, pnts, b.name, name);
      char family[kMaxName + 1] = "";
      check(cg_goto(fn, base, "Zone_t", z, "ZoneBC_t", 1, "BC_t", bc, "end"), path, what);
      const bool has_family = cg_famname_read(family) == CG_OK;
      BoundaryPatch p{block_of_zone[z - 1], from_cgns(pnts), bc_kind(type, family, b.name, name),
                      has_family ? family : name};
      if (!on_a_face(b, p.range))
        input_error("{}: zone '{}': BC '{}' range {} does not lie on a face of the zone", path,
                    b.name, name, str(pnts));
      g.patches.push_back(p);
    }
  }

  void reject_general_connectivity(int z) const {
    const std::string& zone = g.blocks[block_of_zone[z - 1]].name;
    int n = 0;
    check(cg_nconns(fn, base, z, &n), path, fmt::format("zone '{}': reading connectivity", zone));
    if (n == 0) return;
    char name[kMaxName + 1], donor[kMaxName + 1];
    CGNS_ENUMT(GridLocation_t) loc{};
    CGNS_ENUMT(GridConnectivityType_t) type{};
    CGNS_ENUMT(PointSetType_t) ptset{}, donor_ptset{};
    CGNS_ENUMT(ZoneType_t) donor_zone{};
    CGNS_ENUMT(DataType_t) donor_type{};
    cgsize_t npnts = 0, ndonor = 0;
    check(cg_conn_info(fn, base, z, 1, name, &loc, &type, &ptset, &npnts, donor, &donor_zone,
                       &donor_ptset, &donor_type, &ndonor),
          path, fmt::format("zone '{}': reading connectivity", zone));
    input_error(
        "{}: zone '{}': connectivity '{}' ({}) is not supported, expected "
        "GridConnectivity1to1_t",
        path, zone, name, GridConnectivityTypeName[type]);
  }

  void read_connections(int z) {
    const int block = block_of_zone[z - 1];
    const std::string& zone = g.blocks[block].name;
    int n = 0;
    check(cg_n1to1(fn, base, z, &n), path,
          fmt::format("zone '{}': reading 1to1 connectivity", zone));
    for (int i = 1; i <= n; ++i) {
      char name[kMaxName + 1], donor[kMaxName + 1];
      cgsize_t range[6], donor_range[6];
      int t[3];
      check(cg_1to1_read(fn, base, z, i, name, donor, range, donor_range, t), path,
            fmt::format("zone '{}': reading 1to1 connection {}", zone, i));
      const auto it = block_by_name.find(donor);
      if (it == block_by_name.end())
        input_error(
            "{}: zone '{}': connection '{}' names donor zone '{}', which is not in the file", path,
            zone, name, donor);
      check_inside(path, g.blocks[block], range, fmt::format("connection '{}'", name));
      check_inside(path, g.blocks[it->second], donor_range,
                   fmt::format("connection '{}' donor", name));
      static constexpr int kAxes[3] = {1, 2, 3};
      const bool permutation =
          std::is_permutation(std::begin(t), std::end(t), std::begin(kAxes),
                              [](int a, int b) { return std::abs(a) == std::abs(b); });
      if (!permutation)
        input_error(
            "{}: zone '{}': connection '{}' has transform [{},{},{}], expected a signed "
            "permutation of 1,2,3",
            path, zone, name, t[0], t[1], t[2]);
      g.connections.push_back(
          {block, it->second, from_cgns(range), from_cgns(donor_range), {t[0], t[1], t[2]}, name});
    }
  }

  // SIDS asks for both sides of an interface; some writers store one. Add what is missing.
  void add_missing_reverses() {
    auto same_range = [](const FaceRange& a, const FaceRange& b) {
      for (int d = 0; d < 3; ++d)
        if (std::min(a.begin[d], a.end[d]) != std::min(b.begin[d], b.end[d]) ||
            std::max(a.begin[d], a.end[d]) != std::max(b.begin[d], b.end[d]))
          return false;
      return true;
    };
    const std::size_t n = g.connections.size();
    for (std::size_t c = 0; c < n; ++c) {
      const Connection r = reverse_connection(g.connections[c]);
      const bool present =
          std::any_of(g.connections.begin(), g.connections.end(), [&](const Connection& o) {
            return o.block_a == r.block_a && o.block_b == r.block_b &&
                   same_range(o.range_a, r.range_a);
          });
      if (!present) g.connections.push_back(r);
    }
  }
};

}  // namespace

void write_cgns(const std::string& path, const Grid& g, const std::vector<CellField>& fields) {
  check_writable(path, g, fields);
  detail::write_atomically(path, [&](const std::string& tmp) {
    std::remove(tmp.c_str());  // a stale temporary from a crashed run
    CgFile file(tmp, CG_MODE_WRITE, path);
    Writer w{path, g, file.fn()};
    check(cg_base_write(file.fn(), "Base", 3, 3, &w.base), path, "writing the base");
    // SIDS data class, inherited by the coordinates and fields below: nondimensional, in the
    // solver's units (lengths in the grid's unit, flow values scaled by the free stream).
    check(cg_goto(file.fn(), w.base, "end"), path, "writing the base");
    check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), path,
          "writing the base's DataClass");
    w.families();
    std::vector<int> zones;
    for (int b = 0; b < int(g.blocks.size()); ++b) zones.push_back(w.zone(b));
    for (int b = 0; b < int(g.blocks.size()); ++b) {
      w.bcs(b, zones[b]);
      w.connections(b, zones[b]);
      w.solution(b, zones[b], fields);
    }
    file.close(path);
  });
}

Grid read_cgns(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) input_error("{}: no such file", path);
  int file_type = 0;
  no_hdf5_atexit();
  if (cg_is_cgns(path.c_str(), &file_type) != CG_OK) input_error("{}: not a CGNS file", path);
  CgFile file(path, CG_MODE_READ, path);
  Reader r{path, file.fn()};
  r.read_base();
  r.read_families();
  r.read_zones();
  for (int z = 1; z <= int(r.g.blocks.size()); ++z) {
    r.read_bcs(z);
    r.reject_general_connectivity(z);
    r.read_connections(z);
  }
  r.add_missing_reverses();
  return std::move(r.g);
}

}  // namespace sg
