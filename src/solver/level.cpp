#include "solver/level.hpp"

#include <cstdlib>

#include "core/error.hpp"

namespace sg {

FaceView make_face_view(int block, const Layout& lay, const FaceRange& r, Side side) {
  const int d = side_dir(side), t1 = (d + 1) % 3, t2 = (d + 2) % 3;
  FaceView v;
  v.block = block;
  v.side = side;
  v.nl = r.end[t1] - r.begin[t1];
  v.nm = r.end[t2] - r.begin[t2];
  Index3 c0 = r.begin;
  c0[d] = side_high(side) ? lay.n[d] - 1 : 0;
  v.base = lay.idx(c0);
  v.step_l = lay.stride(t1);
  v.step_m = lay.stride(t2);
  v.inward = side_high(side) ? -lay.stride(d) : lay.stride(d);
  v.face_off = side_high(side) ? lay.stride(d) : 0;
  v.sign = side_high(side) ? -1 : 1;
  return v;
}

namespace {

// Copy list for one connection side: each ghost cell of a (depths 1, 2) and the interior cell of b
// it coincides with. Cell centres in doubled index coordinates, c2 = 2c + 1, map exactly through
// b2 = 2 b_begin + T (c2 − 2 a_begin).
par::HaloCopy make_copy(const Connection& cn, const std::vector<FlowBlock>& blocks) {
  const Layout& la = blocks[cn.block_a].lay();
  const Layout& lb = blocks[cn.block_b].lay();
  par::HaloCopy cc;
  cc.block_a = cn.block_a;
  cc.block_b = cn.block_b;
  for (int d = 0; d < 3; ++d) cc.dir_map[d] = std::abs(cn.transform[d]) - 1;
  // Side of a from the fixed index of its range.
  Side side = Side::IMin;
  for (int d = 0; d < 3; ++d)
    if (cn.range_a.begin[d] == cn.range_a.end[d])
      side = make_side(d, cn.range_a.begin[d] != 0 || la.n[d] == 0);
  const FaceView v = make_face_view(cn.block_a, la, cn.range_a, side);
  const int dn = side_dir(side);
  for (int g = 1; g <= NG; ++g)
    for (int m = 0; m < v.nm; ++m)
      for (int l = 0; l < v.nl; ++l) {
        const long ga = v.ghost(l, m, g);
        const Index3 ca = la.cell(ga);
        Index3 cb;
        for (int d = 0; d < 3; ++d) {
          const int db = std::abs(cn.transform[d]) - 1, s = cn.transform[d] > 0 ? 1 : -1;
          const int b2 = 2 * cn.range_b.begin[db] + s * (2 * ca[d] + 1 - 2 * cn.range_a.begin[d]);
          cb[db] = (b2 - 1) / 2;
        }
        for (int d = 0; d < 3; ++d)
          if (cb[d] < 0 || cb[d] >= lb.n[d])
            throw std::logic_error(
                fmt::format("connection '{}' maps ghost cell of block {} (depth {}, normal {}) "
                            "outside block {}",
                            cn.name, cn.block_a, g, dn, cn.block_b));
        cc.dst.push_back(ga);
        cc.src.push_back(lb.idx(cb));
      }
  return cc;
}

}  // namespace

void set_uniform(Level& lv, const Primitive& s, const Gas& gas) {
  const State w = to_conservative(s, gas);
  for (auto& b : lv.blocks) {  // the arrays of other ranks' blocks are empty
    for (int c = 0; c < NVAR; ++c) std::fill(b.W.c[c].begin(), b.W.c[c].end(), w.v[c]);
    std::fill(b.p.begin(), b.p.end(), s.p);
  }
}

Level make_level(std::vector<BlockGeometry> geos, const std::vector<BoundaryPatch>& patches,
                 const std::vector<Connection>& conns, const Primitive& init, const Gas& gas,
                 const par::Partition& part) {
  Level lv;
  lv.part = part;
  lv.patches = patches;
  lv.topology = conns;
  lv.blocks.resize(geos.size());
  lv.op.resize(geos.size());
  lv.rk.resize(geos.size());
  for (std::size_t ib = 0; ib < geos.size(); ++ib) {
    FlowBlock& b = lv.blocks[ib];
    b.geo = std::move(geos[ib]);
    lv.cells += long(b.geo.lay.n.i) * b.geo.lay.n.j * b.geo.lay.n.k;
    if (!lv.mine(int(ib))) continue;
    const long n = b.geo.lay.size;
    OperatorWork& o = lv.op[ib];
    RkWork& rk = lv.rk[ib];
    for (Field* f : {&b.W, &rk.W0, &o.Rc, &o.Rd, &o.R}) f->resize(n);
    b.p.assign(n, 0);
    rk.dt.assign(n, 0);
    for (int d = 0; d < 3; ++d) {
      o.lam[d].assign(n, 1);
      o.scale[d].assign(n, 1);
    }
  }
  for (const auto& p : patches) {
    const Layout& L = lv.blocks[p.block].lay();
    Side side = Side::IMin;
    bool found = false;
    for (int d = 0; d < 3 && !found; ++d)
      if (p.range.begin[d] == p.range.end[d]) {
        side = make_side(d, p.range.begin[d] != 0);
        found = true;
      }
    SG_ASSERT(found);
    BoundaryFaces bf;
    bf.view = make_face_view(p.block, L, p.range, side);
    bf.type = p.type;
    bf.name = p.name;
    lv.boundaries.push_back(std::move(bf));
  }
  lv.motion.resize(lv.boundaries.size());
  for (const auto& c : conns) lv.halo.copies.push_back(make_copy(c, lv.blocks));
  lv.halo.part = part;
  set_uniform(lv, init, gas);
  return lv;
}

std::array<bool, 3> active_directions(const Grid& grid, int ib) {
  std::array<bool, 3> active{};
  for (int d = 0; d < 3; ++d) {
    bool sym[2] = {false, false};
    for (const auto& p : grid.patches)
      if (p.block == ib && p.type == BcType::Symmetry && p.range.begin[d] == p.range.end[d])
        sym[p.range.begin[d] != 0] = true;
    active[d] = !(grid.blocks[ib].cells[d] == 1 && sym[0] && sym[1]);
  }
  return active;
}

void update_face_centres(Level& lv, const Grid& grid) {
  for (auto& bf : lv.boundaries) {
    const FaceView& v = bf.view;
    const Block& blk = grid.blocks[v.block];
    const Layout& L = lv.blocks[v.block].lay();
    const int d = side_dir(v.side);
    bf.centre.resize(v.count());
    for (int m = 0; m < v.nm; ++m)
      for (int l = 0; l < v.nl; ++l) {
        Index3 n0 = L.cell(v.cell(l, m));
        if (side_high(v.side)) n0[d] += 1;
        bf.centre[l + v.nl * m] = face_centre(blk, d, n0);
      }
  }
}

Level make_fine_level(const Grid& grid, const std::string& source, const Primitive& init,
                      const Gas& gas) {
  std::vector<long> cells;
  for (const auto& b : grid.blocks) cells.push_back(b.cell_count());
  const par::Partition part = par::world_partition(cells);
  // The metrics of this rank's blocks; of the others, the layout.
  std::vector<BlockGeometry> geos;
  for (std::size_t ib = 0; ib < grid.blocks.size(); ++ib) {
    const Block& b = grid.blocks[ib];
    const auto active = active_directions(grid, int(ib));
    geos.push_back(part.owns(int(ib)) ? compute_geometry(b, source, active)
                                      : layout_only(b, active));
  }
  Level lv = make_level(std::move(geos), grid.patches, grid.connections, init, gas, part);
  update_face_centres(lv, grid);
  return lv;
}

}  // namespace sg
