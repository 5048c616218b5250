// The stencil of the second-order transpiration wall (docs/theory.md §7b): the directional
// derivative (d·∇) of velocity and pressure at a wall face from the wall-adjacent cells, by
// differences along the cell's own grid lines (so it holds on stretched, curved cells), limited
// by minmod at shocks (T.9).
#pragma once
#include <vector>

#include "bc/taylor.hpp"
#include "solver/level.hpp"

namespace sg {

// (d·∇)q and d·∇p at wall face (l, m) of the view v of block b, from the first interior cell,
// its neighbours along the wall and the next two cells off the wall (interior cells only).
bc::WallPrimitive wall_taylor(const FlowBlock& b, const FaceView& v, int l, int m, Vec3 d,
                              const Gas& gas);

// The second-order wall on a level: the displacement d of every wall face centre and the
// displaced area vectors S' (after Multigrid::set_wall_motion with the same S'), per patch in grid
// order (empty: that patch keeps the first-order condition). Set on the fine level only; the
// coarse levels of FAS keep the first-order wall, which changes the convergence path, not the
// converged fine-level solution.
void set_wall_displacement(Level& lv, const std::vector<std::vector<Vec3>>& disp,
                           const std::vector<std::vector<Vec3>>& displaced_area);

}  // namespace sg
