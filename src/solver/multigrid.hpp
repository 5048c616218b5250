// FAS multigrid (Jameson): levels by 2×2×2 agglomeration of cells (no coarsening across a
// one-cell slab), volume-weighted restriction of the solution, summed residual restriction into
// the forcing P, trilinear prolongation of corrections, first-order dissipation on coarse levels.
// levels = 1 is plain single-grid RK. V-cycle: γ = 1, W-cycle: γ = 2 coarse visits per level.
#pragma once
#include <vector>

#include "solver/rk.hpp"

namespace sg {

struct MultigridParams {
  int levels = 1;
  int gamma = 2;  // 1: V-cycle, 2: W-cycle
};

// How many levels the grid allows (every block dimension of an active direction and every patch
// and connection range must stay divisible by 2 down to the coarsest level).
int max_multigrid_levels(const Grid& g, std::string* reason = nullptr);

// Agglomerates a level's geometry 2×2×2 (1 in inactive directions).
BlockGeometry agglomerate(const BlockGeometry& fine);

class Multigrid {
 public:
  Multigrid(const Grid& grid, const std::string& source, const FlowParams& fp, const RkParams& rk,
            MultigridParams mp);

  // One cycle; returns the fine-level density residual at its start.
  real cycle();
  Level& fine() { return lv_.front(); }
  Level& level(int l) { return lv_[l]; }
  int levels() const { return int(lv_.size()); }
  std::size_t memory_bytes() const;

  // Transfers, public for tests.
  void restrict_solution(int l);        // W_{l+1} = Σ V W_l / V_{l+1}
  void prolongate_correction(int l);    // W_l += I(W_{l+1} − Wstart_{l+1})

 private:
  real cycle_at(int l);  // returns level l's density residual at its start
  std::vector<Level> lv_;
  std::vector<FlowParams> fp_;
  RkParams rk_;
  MultigridParams mp_;
};

}  // namespace sg
