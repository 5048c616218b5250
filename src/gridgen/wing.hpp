// Built-in wing grid generator (layer gridgen): one C-H block around a swept, tapered, untwisted
// wing of streamwise symmetric NACA sections, wall-mounted on the root symmetry plane.
//
// Frame: x streamwise, y normal to the planform (lift), z spanwise, root at z = 0; metres.
// Indices: i and j as in the 2D C grid (airfoil.hpp): i from the lower wake exit around the
// section to the upper wake exit, j from the wall / wake cut / tip sheet (j = 0) to the far field,
// i×j = +k; k from the root symmetry plane (k = 0) past the tip to the outboard far field.
//   k = 0 … k_tip:       the wing, section = the NACA section scaled by the local chord c(z) and
//                        placed at the local leading edge x_le(z) (linear taper and sweep);
//   k_tip … k_close:     the tip closure, the last n_tip_closure cells of the semispan (z_close =
//                        semispan, so the wetted planform is the wing's): the local section, its
//                        thickness scaled by s = ½(1 + cos π(z − z_tip)/(z_close − z_tip)) from 1
//                        to exactly 0;
//   k_close … nk:        the zero-thickness tip sheet (the tip chord line) out to the far field.
// Patches: "wing" Wall on jmin, i ∈ [te_lower, te_upper], k ∈ [0, k_close]; "farfield" Farfield
// on jmax, imin, imax, kmax; "symmetry" Symmetry on kmin.
// Connections (both sides, transform {−1, −2, 3}, node i ↔ ni − i on jmin, bit-identical nodes):
//   "wake_cut"  i ∈ [0, te_lower] ↔ [ni, te_upper], every k;
//   "tip_sheet" i ∈ [te_lower, ni/2] ↔ [te_upper, ni/2], k ∈ [k_close, nk].
//
// Method: one 2D C grid of the section at unit (root) chord from make_airfoil_cgrid (airfoil.hpp),
// then per k plane (a plane z = const):
//  1. thinning (closure region and sheet only): every node moves by (1 − s) w (x_s(i) − x_w, −y_w),
//     (x_w, y_w) its wall node, x_s(i) where that wall node lies on the closed section (its
//     arc-length fraction from the nose, so the sheet keeps the surface spacing) and
//     w = (1 − δ/ℓ)² (δ < ℓ, else 0) of its distance δ from the wall node, ℓ = one root chord:
//     the wall collapses onto the chord line, the far field stays;
//  2. planform: X = x_le(z) b + c_b G_x, Y = c_b G_y with c_b = b c(z) + (1 − b) c_root, G the
//     (thinned) unit-chord node and b(d) a blend of its distance d from the chord segment: b = 1
//     within ¼ root chord (the section and its near field are exactly scaled and translated),
//     then a Gaussian decay to exactly 0 at the far-field distance: every k plane has the same
//     far field (the 2D far field scaled by the root chord, root leading edge at x = 0).
// The map is a similarity transform near the wing and the identity far away; b varies on a scale
// of several chords, so the Jacobian stays positive for ordinary planforms (AGARD 445.6 and far
// beyond); a folded cell is reported as an InputError naming the planform.
// Spanwise nodes: Vinokur's stretching from the uniform spacing at the root to tip_spacing at
// z_tip, the closure uniform at tip_spacing, beyond the tip geometric from tip_spacing, the ratio
// chosen so that the outboard far field lies span_farfield root chords beyond the closed tip.
// These are the spanwise nodes of every k plane, unless span_relax: then a node at distance d
// from the chord segment has z = z_wing(k) + (1 − b)(z_far(k) − z_wing(k)), z_far uniform from
// the root to the outboard far field and b = 1 up to d = ¼ farfield, then ½(1 + cos) to 0 at
// the far field. Everything within a quarter of the far-field distance (5 root chords by default)
// keeps its nodes bit for bit; the far field loses the tip's thin cells, which are flat there
// under Δx, Δy of metres (the multigrid mode of refinement 4, docs/performance.md).
// Symmetric sections only (the sheet is the chord plane); mirror symmetry y → −y is bit-exact.
#pragma once
#include <optional>
#include <string>

#include "mesh/grid.hpp"

namespace sg::gridgen {

struct WingSpec {
  std::string section = "65A004";  // symmetric NACA section: "65A0xx" or 4-digit "00xx"
                                   // (4-digit with the closed Vassberg–Jameson trailing edge)
  double root_chord = 0.5587;      // m (AGARD 445.6)
  double tip_chord = 0.3682;       // m
  double semispan = 0.762;         // m, root (z = 0) to tip
  double sweep_quarter_chord_deg = 45.0;  // quarter-chord sweep; gives the tip leading edge
  std::optional<double> tip_le_x;         // m, leading-edge x of the tip (root LE at x = 0);
                                          // when set it replaces the sweep
  int refinement = 0;  // grid study level: 0 the counts below, 1 ×1.5, 2 ×2, 3 ×3, 4 ×4 per
                       // direction (rounded to multiples of 4 cells per segment)
  // Cell counts. Three multigrid levels need every segment a multiple of 4: n_chord / 2,
  // n_wake, n_normal, n_span + n_tip_closure (the wall patch) and n_outboard (the tip sheet).
  int n_chord = 64;        // wall cells around the section (both surfaces), even, >= 16
  int n_wake = 16;         // cells along each wake branch, >= 2
  int n_normal = 24;       // cells from the wall to the far field, >= 4
  int n_span = 16;         // spanwise cells on the wing, root to tip, >= 2
  int n_tip_closure = 4;   // spanwise cells over which the tip section closes to zero thickness
  int n_outboard = 8;      // spanwise cells from the closed tip to the outboard far field
  double farfield = 20.0;  // section far field (C and exit planes), root chords (>= 20)
  double span_farfield = 10.0;  // outboard far field beyond the tip, root chords (>= 10)
  double wall_spacing = 0.0;    // first-cell height in local chords; 0 = 4 / n_normal²
  double wake_aspect = 0.0;     // of the section grid (CGridSpec::wake_aspect)
  double tip_spacing = 0.0;     // spanwise cell size at the tip in m (the last wing cell and the
                                // first closure cell); 0 = ¼ semispan / n_span
  bool span_relax = false;      // far from the wing, the spanwise nodes blend to a uniform
                                // distribution (root to the outboard far field): no thin tip cells
                                // at the far field
  int smoothing_iterations = 300;  // elliptic sweeps of the 2D section grid (CGridSpec)
};

// Throws sg::InputError naming the WingSpec field and what was expected.
void validate(const WingSpec& spec);

// Cell counts and key indices of the grid a spec gives (after refinement).
struct WingLayout {
  int ni = 0, nj = 0, nk = 0;
  int n_chord = 0, n_wake = 0;
  int n_span = 0, n_tip_closure = 0, n_outboard = 0;
  int te_lower = 0, te_upper = 0, i_le = 0;  // node i of the trailing edge (both sides), nose
  int k_tip = 0, k_close = 0;                // node k of the tip and of the closed tip
  double tip_le_x = 0;                       // m
  double wall_spacing = 0;                   // local chords
  double tip_spacing = 0;                    // m
};
WingLayout wing_layout(const WingSpec& spec);

// The C-H grid described above. Throws sg::InputError for a bad spec.
Grid make_wing_grid(const WingSpec& spec);

// Quality figures of a wing grid.
struct WingGridQuality {
  double min_volume = 0, max_volume = 0;  // m³
  double max_volume_ratio = 0;     // largest ratio of the volumes of two cells sharing a face
                                   // (the wake cut and the tip sheet included)
  double max_face_area_ratio = 0;  // largest ratio of the areas of the two opposite faces of a
                                   // cell (faces normal to one grid direction)
  double min_wall_angle_deg = 0;   // smallest angle between the first j edge and the wall surface
                                   // on the wing (k <= k_tip, trailing edges excluded), 90 = normal
  double tip_spacing = 0;          // spanwise size of the last wing cell at the leading edge, m
  double outboard_ratio = 0;       // growth ratio of the spanwise cells outboard of the tip
  double largest_span_cell = 0;    // largest spanwise cell of the wing at the leading edge, m
  double max_span_growth = 0;      // largest size ratio (>= 1) of neighbouring spanwise cells of
                                   // the wing and the closure at the leading edge
};
WingGridQuality measure_wing_grid(const Grid& grid, const WingSpec& spec);

}  // namespace sg::gridgen
