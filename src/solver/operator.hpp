// The spatial operator: ghost states, then one face-flux kernel templated on the direction,
// then accumulation faces → cells (race-free, deterministic). R = Σ_faces (F_c − D) out of a cell.
#pragma once
#include "numerics/dissipation.hpp"
#include "solver/level.hpp"

namespace sg {

// Point-vortex correction of the far-field state for 2D lifting cases (Thomas & Salas 1986):
// the far field sees the free stream plus the compressible vortex of circulation Γ = ½|q∞| c CL
// at `centre`, so a far field at 20–30 chords gives the lift of an unbounded domain.
struct FarfieldVortex {
  bool enabled = false;
  Vec3 centre{0.25, 0, 0};
  real circulation = 0;  // Γ, positive for positive lift (clockwise when the flow goes along +x)
};

struct FlowParams {
  Gas gas;
  Primitive inf;  // free stream
  DissipationParams diss;
  FarfieldVortex vortex;
};

// The far-field state at x: the free stream, or with the vortex correction
//   q = q∞ + Γβ/(2πr) · (sin θ, −cos θ)/(1 − M² sin²(θ − α)),  β = √(1 − M²),
// θ the polar angle about the vortex, and ρ, p from constant total enthalpy and entropy.
Primitive farfield_state(const FlowParams& fp, Vec3 x);

// Free stream at Mach M, angle of attack α (x–y plane) and sideslip β: ρ = 1, c = 1.
Primitive freestream(real mach, real alpha_deg, real beta_deg, const Gas& gas);

// One evaluation of the spatial operator. It reads the level's geometry (blocks[].geo, the
// boundary faces, the halo), its state (blocks[].W, interior cells) and the boundaries' motion
// (motion: per-face normals, velocities, displacements), and writes only the state's ghost cells
// and pressure and the operator's output (op): the ghosts by the boundary conditions and the halo
// exchange, the spectral radii λ_d and scaling φ_d unless `radii` is false (the RK stages after
// the first keep them), then the convective residual into Rc and, with `dissipation`,
// Rd ← β D(W) + (1 − β) Rd. This is the order every integrator needs; the three parts below are
// public for the bench.
struct Evaluation {
  bool radii = true;
  bool dissipation = true;
  real beta = 1;
};
void evaluate(Level& lv, const FlowParams& fp, const Evaluation& e = {});

// Fills ghost cells of W (boundary conditions and block connections) and the pressure.
void fill_ghosts(Level& lv, const FlowParams& fp);

// Spectral radii λ_d and directional scaling φ_d in every cell, ghosts filled.
void spectral_radii(Level& lv, const FlowParams& fp);

// Convective part into Rc (always) and, if `dissipation`, Rd ← β D(W) + (1 − β) Rd.
// Expects fill_ghosts (and spectral_radii when dissipation is evaluated) to have run on W.
void residual(Level& lv, const FlowParams& fp, bool dissipation, real beta);

// The widest vector instruction set these kernels were compiled for (STILLGRID_NATIVE), not what
// the CPU offers: "AVX-512", "AVX2", "AVX", "SSE2" or "scalar".
const char* kernel_isa();

}  // namespace sg
