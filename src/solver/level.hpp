// One grid level of the flow solver: per block the geometry and the flow arrays, the boundary
// face views and the connection copy lists. The fine level is built from the grid; coarse
// multigrid levels are built by agglomeration with the same structure, so every kernel runs on
// every level unchanged.
#pragma once
#include <string>
#include <vector>

#include "bc/ghost.hpp"
#include "mesh/grid.hpp"
#include "mesh/metrics.hpp"
#include "solver/field.hpp"

namespace sg {

// A patch of a block face seen from the block (STYLE.md §4): maps face-local (l, m) and depth g
// (1 = next to the face) to flat indices of ghost and interior cells and of the face.
struct FaceView {
  int block = 0;
  Side side = Side::IMin;
  int nl = 0, nm = 0;  // face cells along the two tangential directions
  long base = 0;       // flat index of the interior cell at (0, 0), depth 1
  long step_l = 0, step_m = 0;
  long inward = 0;    // flat stride pointing into the block
  long face_off = 0;  // face flat index = interior cell flat index + face_off
  real sign = 1;      // sign * S points into the block

  long cell(int l, int m) const { return base + l * step_l + m * step_m; }
  long ghost(int l, int m, int g) const { return cell(l, m) - g * inward; }
  long interior(int l, int m, int g) const { return cell(l, m) + (g - 1) * inward; }
  long face(int l, int m) const { return cell(l, m) + face_off; }
  int count() const { return nl * nm; }
};

FaceView make_face_view(int block, const Layout& lay, const FaceRange& r, Side side);

struct BoundaryFaces {
  FaceView view;
  BcType type = BcType::Wall;
  std::string name;
  std::vector<Vec3> centre;  // face centres (l + nl m), fine level only
  // Wall motion (moving grid or transpiration), per face l + nl m; empty for a fixed wall: the
  // inward unit normal of the actual wall and the wall's velocity along it.
  std::vector<Vec3> normal;
  std::vector<real> vbn;
  // The second-order transpiration wall (fine level only, solver/wall_taylor.hpp): the
  // displacement d of each face centre, and (d·∇)q frozen for the ghost cells (empty: taken
  // from the current state); empty for the first-order condition.
  std::vector<Vec3> disp, frozen_dq;
};

// Ghost cells of block a filled from interior cells of block b: dst[a] ← src[b]. dir_map maps a's
// grid directions to b's (for directional quantities such as spectral radii).
struct ConnectionCopy {
  int block_a = 0, block_b = 0;
  std::vector<long> dst, src;
  std::array<int, 3> dir_map{0, 1, 2};
};

struct FlowBlock {
  BlockGeometry geo;
  Field W, W0, Rc, Rd, R;                  // state, stage start, residual parts (R: scratch)
  std::vector<real> p, dt;                 // pressure, local time step
  std::array<std::vector<real>, 3> lam;    // cell spectral radii per direction
  std::array<std::vector<real>, 3> scale;  // directional dissipation scaling φ_d
  Field P, Wstart;                         // coarse levels: FAS forcing, restricted state
  Field Q;                                 // dual time: the old-time-level part of the BDF term
  const Layout& lay() const { return geo.lay; }
  long interior_index(int i, int j, int k) const {
    return i + long(geo.lay.n.i) * (j + long(geo.lay.n.j) * k);
  }
};

struct Level {
  std::vector<FlowBlock> blocks;
  std::vector<BoundaryFaces> boundaries;
  std::vector<ConnectionCopy> connections;
  std::vector<BoundaryPatch> patches;  // topology at this level's resolution
  std::vector<Connection> topology;
  long cells = 0;
  // Dual time stepping: the unsteady residual is R + Q + c V W with c = 3/(2Δt) (BDF2) or 1/Δt
  // (BDF1) and Q holding the old time levels; c = 0 for steady problems.
  real time_coef = 0;
};

// The full residual of cell c: Rc − Rd, plus the multigrid forcing and the physical-time terms
// when present.
inline State full_residual(const FlowBlock& b, long c, real time_coef) {
  State r = b.Rc.at(c) - b.Rd.at(c);
  if (!b.P.c[0].empty()) r = r + b.P.at(c);
  if (time_coef != 0) r = r + b.Q.at(c) + (time_coef * b.geo.vol[c]) * b.W.at(c);
  return r;
}

// Builds a level from block geometries and the topology (node ranges at this level).
Level make_level(std::vector<BlockGeometry> geos, const std::vector<BoundaryPatch>& patches,
                 const std::vector<Connection>& conns, const Primitive& init, const Gas& gas);

// A direction is inactive when the block is one cell thick between two symmetry planes (a 2D
// slab): no flux crosses it and it takes no part in the time step or the dissipation scaling.
std::array<bool, 3> active_directions(const Grid& grid, int block);

// The fine level of a grid.
Level make_fine_level(const Grid& grid, const std::string& source, const Primitive& init,
                      const Gas& gas);

// Face centres of the boundary patches of the fine level from the grid nodes (loads, moments).
void update_face_centres(Level& lv, const Grid& grid);

// Sets W to a uniform state everywhere (ghosts included).
void set_uniform(Level& lv, const Primitive& s, const Gas& gas);

}  // namespace sg
