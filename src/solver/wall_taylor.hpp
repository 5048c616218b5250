// The stencil of the second-order transpiration wall (docs/theory.md §7b): the directional
// derivative (d·∇)q at a wall face from the wall-adjacent cells, by differences along the cell's
// own grid lines (so it holds on stretched, curved cells) over at least twice |d|, limited by
// minmod at shocks (T.9).
#pragma once
#include <vector>

#include "bc/taylor.hpp"
#include "solver/level.hpp"

namespace sg {

// (d·∇)q at wall face (l, m) of the view v of block b, from the first interior cell and its
// neighbours along the wall: the part along the wall by differences along the cell's own grid
// lines, the part off it by continuity (T.12, T.13).
Vec3 wall_taylor(const FlowBlock& b, const FaceView& v, int l, int m, Vec3 d);

// The second-order wall on a level: the displacement d of every wall face centre (after
// Multigrid::set_wall_motion) and the face centres of the mean wall, on which the loads of (T.11)
// act, per patch in grid order (empty: that patch keeps the first-order condition). Set on the
// fine level only; the coarse levels of FAS keep the first-order wall, which changes the
// convergence path, not the converged fine-level solution.
void set_wall_displacement(Level& lv, const std::vector<std::vector<Vec3>>& disp,
                           const std::vector<std::vector<Vec3>>& mean_centre);

// Freezes (d·∇)q of every second-order wall face at its value for the current state and
// displacement: the ghost cells use it until the next call, also when set_wall_displacement
// changes d in between (T.14). The loads always take it from the current state.
void freeze_wall_taylor(Level& lv);

}  // namespace sg
