// Damping and frequency of a free response: the sum of damped oscillations
//   y(t_k) = Σ_i c_i z_i^k,  z_i = e^{(σ_i + iω_i) Δt},
// that fits equally spaced samples, by the matrix pencil method (Hua & Sarkar,
// IEEE Trans. ASSP 38(5), 1990; Sarkar & Pereira, IEEE AP Mag. 37(1), 1995):
// the Hankel matrix of the samples, its leading right singular vectors V
// (the model order: singular values above sv_tol × the largest), the poles
// the eigenvalues of V₁⁺V₂ (V without its last / first row), the amplitudes by
// least squares. Exact for a sum of exponentials; the aerodynamic lags of a
// flow response show as real (non-oscillatory) poles beside the structural
// branches. PETSc-free (tests/test_aeroelastic.cpp).
#pragma once

#include <vector>

namespace sdeu {

struct DampedMode {
  double growth = 0.0;    // σ, per unit of t (> 0: grows)
  double frequency = 0.0; // ω ≥ 0
  double amplitude = 0.0; // of the real oscillation at the window's start (2|c| for a pair)
  double end_amplitude = 0.0; // at the window's end
  // logarithmic decrement δ = −2πσ/ω: the log of the ratio of successive peaks
  double log_decrement() const;
};

// Modes of y sampled at spacing dt, oscillatory ones once (ω > 0), largest
// end_amplitude first. max_order: the most exponentials (pairs count two).
std::vector<DampedMode> fit_damped_modes(const std::vector<double> &y, double dt, int max_order = 12,
                                         double sv_tol = 1e-7);

} // namespace sdeu
