// The spatial operator: ghost states, then one face-flux kernel templated on the direction,
// then accumulation faces → cells (race-free, deterministic). R = Σ_faces (F_c − D) out of a cell.
#pragma once
#include "numerics/dissipation.hpp"
#include "solver/level.hpp"

namespace sg {

struct FlowParams {
  Gas gas;
  Primitive inf;  // free stream
  DissipationParams diss;
};

// Free stream at Mach M, angle of attack α (x–y plane) and sideslip β: ρ = 1, c = 1.
Primitive freestream(real mach, real alpha_deg, real beta_deg, const Gas& gas);

// Fills ghost cells of W (boundary conditions and block connections) and the pressure.
void fill_ghosts(Level& lv, const FlowParams& fp);

// Spectral radii λ_d and directional scaling φ_d in every cell, ghosts filled.
void spectral_radii(Level& lv, const FlowParams& fp);

// Convective part into Rc (always) and, if `dissipation`, Rd ← β D(W) + (1 − β) Rd.
// Expects fill_ghosts (and spectral_radii when dissipation is evaluated) to have run on W.
void residual(Level& lv, const FlowParams& fp, bool dissipation, real beta);

}  // namespace sg
