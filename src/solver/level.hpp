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
#include "par/halo.hpp"
#include "par/partition.hpp"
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
};

// The motion of a boundary patch as the wall conditions and the loads see it, per face
// l + nl m; every array is empty for a patch at rest. Only Multigrid sets it (from the moving
// grid's face volume rates, or from the transpiration wall).
struct BoundaryMotion {
  // The inward unit normal of the actual wall and the wall's velocity along it.
  std::vector<Vec3> normal;
  std::vector<real> vbn;
  // The second-order transpiration wall (fine level only, solver/wall_taylor.hpp): the
  // displacement d of each face centre, and (d·∇)q frozen for the ghost cells (empty: taken
  // from the current state); empty for the first-order condition.
  std::vector<Vec3> disp, frozen_dq;
};

// A block of a level: its geometry and its flow state, the conservative variables W with their
// ghost cells and the pressure p that fill_ghosts derives from them.
struct FlowBlock {
  BlockGeometry geo;
  Field W;
  std::vector<real> p;
  const Layout& lay() const { return geo.lay; }
  long interior_index(int i, int j, int k) const {
    return i + long(geo.lay.n.i) * (j + long(geo.lay.n.j) * k);
  }
};

// What an evaluation of the spatial operator leaves in a block (solver/operator.hpp): the
// convective and dissipative residuals, and the spectral radii and their directional scaling,
// which the time step and the residual smoothing read too. R is scratch: the operator sums the
// blended dissipation of the RK stages in it during an evaluation, and between evaluations the
// integrators use it (the RK smoother's full residual, the multigrid's corrections), so that the
// largest level carries one scratch field, not one per user.
struct OperatorWork {
  Field Rc, Rd, R;
  std::array<std::vector<real>, 3> lam;    // cell spectral radii per direction
  std::array<std::vector<real>, 3> scale;  // directional dissipation scaling φ_d
};

// The RK smoother's workspace in a block (solver/rk.hpp): the state at the start of the stages
// and the local time step.
struct RkWork {
  Field W0;
  std::vector<real> dt;
};

// A coarse multigrid level's terms in a block: the FAS forcing P and the state restricted from
// the finer level, from which the correction is measured.
struct CoarseTerms {
  Field P, Wstart;
};

// One grid level: per block its geometry and state (blocks), the boundary patches and the halo,
// the boundaries' motion, the operator's output, and the workspaces of the integrators that run
// on it. The integrators change the state and their own workspace only; the motion and, for a
// moving grid, the geometry are set through Multigrid.
struct Level {
  // Every block's geometry is held by every rank; the flow arrays, the operator's output and the
  // workspaces only by the block's owner (part): empty elsewhere.
  std::vector<FlowBlock> blocks;
  par::Partition part;
  std::vector<BoundaryFaces> boundaries;
  par::Halo halo;                      // the ghost cells copied across block connections
  std::vector<BoundaryPatch> patches;  // topology at this level's resolution
  std::vector<Connection> topology;
  long cells = 0;
  std::vector<BoundaryMotion> motion;  // per boundary
  std::vector<OperatorWork> op;        // per block
  std::vector<RkWork> rk;              // per block
  std::vector<CoarseTerms> coarse;     // per block; empty on the finest level
  // Dual time stepping: the unsteady residual is R + Q + c V W with c = 3/(2Δt) (BDF2) or 1/Δt
  // (BDF1) and Q (per block) holding the old time levels; c = 0 and no Q for steady problems.
  real time_coef = 0;
  std::vector<Field> Q;

  bool mine(int ib) const { return part.owns(ib); }
  // The rank that owns boundary patch p (its block's), for the ordered reductions.
  int patch_owner(int p) const { return part.owner_of(boundaries[p].view.block); }
  int block_owner(int ib) const { return part.owner_of(ib); }
};

// The full residual of cell c of block ib: Rc − Rd, plus the multigrid forcing and the
// physical-time terms when present.
inline State full_residual(const Level& lv, int ib, long c) {
  const OperatorWork& o = lv.op[ib];
  State r = o.Rc.at(c) - o.Rd.at(c);
  if (!lv.coarse.empty()) r = r + lv.coarse[ib].P.at(c);
  if (lv.time_coef != 0) {
    const FlowBlock& b = lv.blocks[ib];
    r = r + lv.Q[ib].at(c) + (lv.time_coef * b.geo.vol[c]) * b.W.at(c);
  }
  return r;
}

// Builds a level from block geometries and the topology (node ranges at this level), its flow
// arrays allocated for the blocks `part` gives this rank.
Level make_level(std::vector<BlockGeometry> geos, const std::vector<BoundaryPatch>& patches,
                 const std::vector<Connection>& conns, const Primitive& init, const Gas& gas,
                 const par::Partition& part);

// A direction is inactive when the block is one cell thick between two symmetry planes (a 2D
// slab): no flux crosses it and it takes no part in the time step or the dissipation scaling.
std::array<bool, 3> active_directions(const Grid& grid, int block);

// The fine level of a grid, its blocks shared among the ranks of the run by cells
// (par::world_partition).
Level make_fine_level(const Grid& grid, const std::string& source, const Primitive& init,
                      const Gas& gas);

// Face centres of the boundary patches of the fine level from the grid nodes (loads, moments).
void update_face_centres(Level& lv, const Grid& grid);

// Sets W to a uniform state everywhere (ghosts included).
void set_uniform(Level& lv, const Primitive& s, const Gas& gas);

}  // namespace sg
