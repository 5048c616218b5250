// The reduced-order route to a flutter boundary (DESIGN.md §4, docs/validation.md §6): the
// generalised aerodynamic forces (GAF) of a Mach number identified from forced-motion runs, one
// smooth pulse per mode on the grid that never moves, as a rational function of the reduced
// frequency (Roger's form), then coupled with the modal equations into one linear state-space
// system whose eigenvalues give ζ and ω of every aeroelastic branch at any speed (a root locus).
//
//   GAF          Q̂_ij(ik) = Q_i(ω) / (q∞ ξ_j(ω)), k = ω b / U, from the Fourier integrals of
//                the recorded loads Q_i(t) (less their value before the pulse) and the pulse
//                ξ_j(t) of run j, at the k where the pulse's spectrum is above 10⁻³ of its peak;
//                at fixed Mach number the inviscid GAF per unit q∞ depends on k alone, so one
//                set of runs serves every V_f.
//   RFA          Q̂(p) ≈ A0 + A1 p + A2 p² + Σ_l A_{l+2} p / (p + β_l), p = s b / U, each
//                element a real linear least-squares fit over the sampled k (Re and Im).
//   state space  M ξ'' + C ξ' + K ξ = q∞ Q̂ ξ with x_l' = ξ' − β_l (U/b) x_l, i.e.
//                  y = (ξ, ξ', x_1 … x_L),  y' = A(U, ρ) y,
//                  (M − q∞ (b/U)² A2) ξ'' = −(K − q∞ A0) ξ − (C − q∞ (b/U) A1) ξ' + q∞ Σ A_{l+2}
//                  x_l
//                its complex eigenvalues s = −ζω_n ± iω_n√(1−ζ²) the aeroelastic branches.
//   BDF2 (dt > 0) the modal equations as the time-domain runs integrate them: ξ' and ξ'' by the
//                BDF2 difference D(z) = (3 − 4/z + 1/z²)/(2Δt), z = e^{sΔt}, so each oscillatory
//                root of the state space is refined by Newton on
//                  det T(s) = det(M D² + C D + K − q∞ Q̂(s b/U)) = 0,
//                the GAF fit standing for the discrete loads at z (they were measured on the
//                same step); s = ln z / Δt is what the damping identification of a time-domain
//                run sees (BDF2 damps a pure oscillator by ζ ≈ 7e-4 at 44 steps per cycle).
//   flutter      the lowest speed at which the damping of an oscillatory branch crosses zero,
//                from a scan of the speed range refined by bisection; further crossings (a hump
//                mode) reported.
#pragma once
#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "structure/modal_integrator.hpp"

namespace sg::structure {

// ξ_m(t) = A exp(−(t − t0)² / (2σ²)) for the pulsed mode m (0-based), the other modes at rest.
struct GaussianPulse {
  int mode = 0;
  double amplitude = 1e-4;
  double sigma = 0.005;  // [s]
  double t0 = 0.03;      // [s], 6σ: the pulse starts from rest (e^{−18})
  // [s] > 0: ξ' the BDF2 difference of ξ on this step, (3ξ(t) − 4ξ(t − Δt) + ξ(t − 2Δt))/(2Δt),
  // the wall velocity a coupled run gives the same ξ samples; 0: the exact derivative.
  double dt = 0;
  ModalState at(double t, int n_modes) const;
};

// One forced-motion run: the pulsed mode's ξ(t) and every generalised force Q_i(t) [SI], sampled
// every dt seconds from the first step.
struct PulseRun {
  int mode = 0;
  double dt = 0;
  std::vector<double> xi;
  std::vector<std::vector<double>> q;  // [i][sample]
};

using CMatrix = Eigen::MatrixXcd;

struct GafSamples {
  std::vector<double> k;   // reduced frequencies ω b / U
  std::vector<CMatrix> q;  // Q̂(ik) per unit dynamic pressure [n × n]
};

// Q̂ at `n_k` reduced frequencies from 0 (spaced as the square, denser at low k) to k_max, or
// (k_max ≤ 0, or lower) to where the weakest pulse spectrum falls to 10⁻³ of its peak, or
// Nyquist; runs: one per mode (any order), b [m], U [m/s], q∞ [Pa] of the runs.
// InputError on a missing mode, unequal records or a pulse with no spectrum.
GafSamples gaf_from_pulses(const std::vector<PulseRun>& runs, double b, double speed, double qinf,
                           double k_max = 0, int n_k = 40);

struct Rfa {
  std::vector<double> beta;        // lag roots β_l (reduced)
  std::vector<Eigen::MatrixXd> a;  // A0, A1, A2, A3 … (3 + L matrices)
  double rms_error = 0;            // of the fit, relative to the largest |Q̂|
  CMatrix eval(std::complex<double> p) const;
};

// The lag roots, when `beta` is empty, log-spaced from k_max/80 to k_max/2 of the sampled range.
// Each sample's residual is weighted by 1/(1 + (k/k_c)²), k_c = k_max/8 when `k_c` < 0, none when
// 0: the aerodynamic damping (Im Q̂ at the flutter k, a few per cent of |Q̂|) is fitted where it
// matters rather than the added-mass growth at high k. rms_error is of the unweighted residual.
Rfa fit_rfa(const GafSamples& s, std::vector<double> beta = {}, int n_lags = 4, double k_c = -1);

struct RomRoot {
  std::complex<double> s;      // eigenvalue [1/s]
  double zeta = 0, omega = 0;  // ζ = −Re s/|s|, ω = |s| [rad/s]
};

// The coupled model: modes (ω_i, ζ_i, m_i), the GAF fit, the reference length b [m] of the
// reduced frequency and the free-stream density ρ∞ [kg/m³].
struct AeroelasticRom {
  std::vector<ModeParams> modes;
  Rfa rfa;
  double b = 1;
  double rho = 1;
  double dt = 0;  // [s] > 0: the modal equations by BDF2 on this step, as in the time domain
  Eigen::MatrixXd system(double speed) const;  // A(U)
  // T(s) = M D(s)² + C D(s) + K − q∞ Q̂(s b/U), D(s) = s (dt = 0) or the BDF2 difference.
  CMatrix dynamic_matrix(std::complex<double> s, double speed) const;
  // The oscillatory roots (Im s > 0), by increasing ω; with dt > 0 refined to the BDF2
  // structure (a root whose Newton iteration does not converge is left out).
  std::vector<RomRoot> roots(double speed) const;
};

struct RomFlutter {
  std::optional<double> speed, omega;  // the lowest crossing, refined
  int branch = -1;                     // its rank by frequency among the oscillatory roots
  std::vector<double> other_speeds;    // further crossings (either direction), refined
  std::string note;                    // no crossing in the range, in words
};

// Scans [u_lo, u_hi] in n_scan steps for sign changes of the least damping over the oscillatory
// roots, and bisects each to rel_tol.
RomFlutter rom_flutter(const AeroelasticRom& m, double u_lo, double u_hi, int n_scan = 200,
                       double rel_tol = 1e-6);

}  // namespace sg::structure
