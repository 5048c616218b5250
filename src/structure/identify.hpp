// Frequency and damping identification from a sampled response (docs/structure.md §4): the matrix
// pencil method (Hua & Sarkar 1990) fits x_k = Σ_m c_m z_m^k, z_m = exp(s_m Δt), to uniform
// samples; each complex pair s = −ζω_n ± iω_n√(1−ζ²) is one damped mode. A constant offset is one
// more pole (z = 1), so a non-zero mean needs no detrending; short records (2–4 cycles) suffice
// for noise-free or mildly noisy data.
#pragma once
#include <vector>

namespace sg::structure {

struct IdentifiedMode {
  double freq_hz = 0;         // undamped natural frequency ω_n/2π = |s|/2π
  double damped_freq_hz = 0;  // ω_d/2π = |Im s|/2π
  double zeta = 0;            // ζ = −Re s / |s| (negative: growing)
  double amplitude = 0;       // 2|c| (peak of the oscillation at the first sample)
  double phase = 0;           // arg c [rad]: x ≈ A e^{σt} cos(ω_d t + phase)
};

struct IdentifyOptions {
  int n_modes = 1;               // damped modes (complex pole pairs) to fit
  bool fit_mean = true;          // one real pole for a constant offset (z ≈ 1)
  double pencil_fraction = 0.4;  // pencil parameter L = fraction · N (Hua & Sarkar: N/3..N/2)
};

// Damped modes of the samples x (time step dt [s]), largest amplitude first. Throws
// sg::InputError on dt ≤ 0, non-finite samples, or fewer than 4 samples per fitted pole.
std::vector<IdentifiedMode> identify_modes(const std::vector<double>& x, double dt,
                                           const IdentifyOptions& opt = {});

// The dominant (largest-amplitude) damped mode of x.
IdentifiedMode identify_dominant(const std::vector<double>& x, double dt);

// Complex poles s_m [1/s] of the fit (all of them, including real ones), for diagnostics.
struct PoleFit {
  std::vector<double> re, im;          // s_m = re + i im
  std::vector<double> amp_re, amp_im;  // c_m
};
PoleFit matrix_pencil(const std::vector<double>& x, double dt, int n_poles, double pencil_fraction);

}  // namespace sg::structure
