// libFuzzer target for sg::read_cgns. CGNS files are HDF5 files, and fuzzing their bytes would
// mostly exercise the HDF5 parser (a third-party shared library, not instrumented here). This
// target instead decodes the fuzz input into the content of a small CGNS file (zones and their
// sizes, node edits including non-finite values, ordinals, families, BCs with arbitrary ranges,
// types and locations, 1-to-1 connections with arbitrary ranges, donors and transforms, general
// connectivity), writes it with the CGNS library, and reads it back: read_cgns, validate_topology
// and, on a valid grid, compute_geometry on each block. Whatever the library refuses to write is
// left out; the file is read as far as it got. Bad input must end in sg::InputError.
// The files are written as ADF, not HDF5: the CGNS calls the reader makes are the same, and under
// the sanitizers an ADF round trip is about ten times faster than an HDF5 one.
#include <cgnslib.h>
#include <fuzzer/FuzzedDataProvider.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "gridio/cgns_io.hpp"
#include "mesh/grid.hpp"
#include "mesh/metrics.hpp"

namespace {

const std::string& scratch_file() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / fmt::format("sg_fuzz_cgns_{}.cgns", getpid()))
          .string();
  return path;
}

constexpr CGNS_ENUMT(BCType_t) kBcTypes[] = {
    CGNS_ENUMV(BCWallInviscid), CGNS_ENUMV(BCFarfield),       CGNS_ENUMV(BCSymmetryPlane),
    CGNS_ENUMV(BCWall),         CGNS_ENUMV(BCInflow),         CGNS_ENUMV(FamilySpecified),
    CGNS_ENUMV(BCGeneral),      CGNS_ENUMV(BCTypeUserDefined)};
constexpr CGNS_ENUMT(GridLocation_t) kLocations[] = {
    CGNS_ENUMV(Vertex), CGNS_ENUMV(IFaceCenter), CGNS_ENUMV(JFaceCenter), CGNS_ENUMV(KFaceCenter),
    CGNS_ENUMV(CellCenter)};
const char* const kFamilies[] = {"wall", "far", "sym"};

struct Zone {
  std::string name;
  cgsize_t cells[3];
};

template <class T, std::size_t N>
T pick(FuzzedDataProvider& in, const T (&table)[N]) {
  return table[in.ConsumeIntegralInRange<std::size_t>(0, N - 1)];
}

// A 1-based vertex range: usually a whole face of the zone (side 0..5), else six small or
// arbitrary integers.
void consume_range(FuzzedDataProvider& in, const Zone& z, cgsize_t r[6]) {
  const int mode = in.ConsumeIntegralInRange(0, 3);
  if (mode < 2) {
    const int side = in.ConsumeIntegralInRange(0, 5), d = side / 2;
    for (int e = 0; e < 3; ++e) {
      r[e] = 1;
      r[3 + e] = z.cells[e] + 1;
    }
    r[d] = r[3 + d] = side % 2 ? z.cells[d] + 1 : 1;
  } else if (mode == 2) {
    for (int e = 0; e < 6; ++e) r[e] = in.ConsumeIntegralInRange<cgsize_t>(-1, 6);
  } else {
    for (int e = 0; e < 6; ++e) r[e] = in.ConsumeIntegral<cgsize_t>();
  }
}

// Writes the file described by the input; stops at the first call the library refuses.
void write_file(FuzzedDataProvider& in, const std::string& path) {
  int fn = 0, base = 0;
  if (cg_set_file_type(CG_FILE_ADF) != CG_OK || cg_open(path.c_str(), CG_MODE_WRITE, &fn) != CG_OK)
    std::abort();
  auto write = [&] {
    const int cell_dim = in.ConsumeIntegralInRange(0, 15) == 0 ? 2 : 3;
    if (cg_base_write(fn, "Base", cell_dim, 3, &base) != CG_OK) return;
    const int nfam = in.ConsumeIntegralInRange(0, 3);
    for (int f = 0; f < nfam; ++f) {
      int fam = 0, fambc = 0;
      if (cg_family_write(fn, base, kFamilies[f], &fam) != CG_OK) return;
      if (in.ConsumeBool() &&
          cg_fambc_write(fn, base, fam, "FamBC", pick(in, kBcTypes), &fambc) != CG_OK)
        return;
    }
    // Boxes side by side along x with common j and k sizes, so that imax of one zone can meet
    // imin of the next.
    std::vector<Zone> zones(in.ConsumeIntegralInRange(1, 3));
    const cgsize_t nj = in.ConsumeIntegralInRange(1, 3), nk = in.ConsumeIntegralInRange(1, 3);
    for (std::size_t z = 0; z < zones.size(); ++z) {
      Zone& zone = zones[z];
      zone.name = fmt::format("zone{}", z + 1);
      zone.cells[0] = in.ConsumeIntegralInRange(1, 3);
      zone.cells[1] = nj;
      zone.cells[2] = nk;
      cgsize_t size[9] = {zone.cells[0] + 1, nj + 1, nk + 1, zone.cells[0], nj, nk, 0, 0, 0};
      int id = 0;
      if (cg_zone_write(fn, base, zone.name.c_str(), size, CGNS_ENUMV(Structured), &id) != CG_OK)
        return;
      const int ordinal = in.ConsumeIntegralInRange(-1, 3);
      if (ordinal >= 0 &&
          (cg_goto(fn, base, "Zone_t", id, "end") != CG_OK || cg_ordinal_write(ordinal) != CG_OK))
        return;
      const std::size_t n = std::size_t(size[0] * size[1] * size[2]);
      std::vector<double> x[3];
      for (auto& c : x) c.resize(n);
      for (cgsize_t k = 0; k <= nk; ++k)
        for (cgsize_t j = 0; j <= nj; ++j)
          for (cgsize_t i = 0; i <= zone.cells[0]; ++i) {
            const std::size_t p = std::size_t(i + size[0] * (j + size[1] * k));
            x[0][p] = double(z) + double(i) / double(zone.cells[0]);
            x[1][p] = double(j) / double(nj);
            x[2][p] = double(k) / double(nk);
          }
      for (int e = in.ConsumeIntegralInRange(0, 3); e > 0; --e) {
        const std::size_t p = in.ConsumeIntegralInRange<std::size_t>(0, n - 1);
        const int d = in.ConsumeIntegralInRange(0, 2);
        x[d][p] = in.ConsumeBool() ? std::bit_cast<double>(in.ConsumeIntegral<std::uint64_t>())
                                   : in.ConsumeFloatingPointInRange(-2.0, 4.0);
      }
      static const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
      for (int d = 0; d < 3; ++d) {
        int coord = 0;
        if (cg_coord_write(fn, base, id, CGNS_ENUMV(RealDouble), names[d], x[d].data(), &coord) !=
            CG_OK)
          return;
      }
    }
    const int nbc = in.ConsumeIntegralInRange(0, 10);
    for (int b = 0; b < nbc; ++b) {
      const int z = in.ConsumeIntegralInRange<int>(0, int(zones.size()) - 1);
      cgsize_t r[6];
      consume_range(in, zones[z], r);
      const bool list = in.ConsumeIntegralInRange(0, 15) == 0;
      int bc = 0;
      const std::string name = fmt::format("bc{}", b + 1);
      if (cg_boco_write(fn, base, z + 1, name.c_str(), pick(in, kBcTypes),
                        list ? CGNS_ENUMV(PointList) : CGNS_ENUMV(PointRange), list ? 1 : 2, r,
                        &bc) != CG_OK)
        return;
      if (in.ConsumeBool() &&
          cg_boco_gridlocation_write(fn, base, z + 1, bc, pick(in, kLocations)) != CG_OK)
        return;
      if (in.ConsumeBool() &&
          (cg_goto(fn, base, "Zone_t", z + 1, "ZoneBC_t", 1, "BC_t", bc, "end") != CG_OK ||
           cg_famname_write(pick(in, kFamilies)) != CG_OK))
        return;
    }
    const int nconn = in.ConsumeIntegralInRange(0, 6);
    for (int c = 0; c < nconn; ++c) {
      const int z = in.ConsumeIntegralInRange<int>(0, int(zones.size()) - 1);
      // Donor: usually the next zone (the natural neighbour), possibly itself or a missing name.
      const int d = in.ConsumeIntegralInRange<int>(0, int(zones.size()));
      const std::string donor = d < int(zones.size()) ? zones[d].name : "nowhere";
      cgsize_t range[6], donor_range[6];
      int t[3] = {1, 2, 3};
      if (in.ConsumeBool() && d < int(zones.size())) {
        // imax of z onto imin of d.
        const cgsize_t ri[6] = {zones[z].cells[0] + 1, 1, 1, zones[z].cells[0] + 1, nj + 1, nk + 1};
        const cgsize_t di[6] = {1, 1, 1, 1, nj + 1, nk + 1};
        std::copy(ri, ri + 6, range);
        std::copy(di, di + 6, donor_range);
      } else {
        consume_range(in, zones[z], range);
        consume_range(in, zones[d < int(zones.size()) ? d : z], donor_range);
        for (int& v : t) v = in.ConsumeIntegralInRange(-4, 4);
      }
      int id = 0;
      const std::string name = fmt::format("conn{}", c + 1);
      if (cg_1to1_write(fn, base, z + 1, name.c_str(), donor.c_str(), range, donor_range, t, &id) !=
          CG_OK)
        return;
    }
    if (in.ConsumeIntegralInRange(0, 15) == 0) {
      cgsize_t pts[6] = {1, 1, 1, 1, 2, 2}, donor_pts[6] = {1, 1, 1, 1, 2, 2};
      int id = 0;
      cg_conn_write(fn, base, 1, "overset", CGNS_ENUMV(Vertex), CGNS_ENUMV(Overset),
                    CGNS_ENUMV(PointRange), 2, pts, zones[0].name.c_str(), CGNS_ENUMV(Structured),
                    CGNS_ENUMV(PointListDonor), CGNS_ENUMV(Integer), 2, donor_pts, &id);
    }
  };
  write();
  if (cg_close(fn) != CG_OK) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  std::remove(scratch_file().c_str());
  write_file(in, scratch_file());
  sg::Grid g;
  try {
    g = sg::read_cgns(scratch_file());
  } catch (const sg::InputError& e) {
    sg::fuzz::report("read_cgns", e);
    return 0;
  }
  // In the order of a case: the topology is validated (node counts, finite coordinates, ranges,
  // connections) before any geometry is computed.
  try {
    sg::validate_topology(g, "fuzz.cgns");
    sg::fuzz::report_ok("validate_topology");
  } catch (const sg::InputError& e) {
    sg::fuzz::report("validate_topology", e);
    return 0;
  }
  for (const auto& b : g.blocks) {
    try {
      sg::compute_geometry(b, "fuzz.cgns");
      sg::fuzz::report_ok("compute_geometry");
    } catch (const sg::InputError& e) {
      sg::fuzz::report("compute_geometry", e);
    }
  }
  return 0;
}
