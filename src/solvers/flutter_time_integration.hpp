// The typical section (flutter_model.hpp) in the time domain, coupled to the
// nonlinear flow by `sdeu unsteady -unsteady_aeroelastic true`
// (solvers/unsteady_aeroelastic.hpp).
//
// Eqs. (9-25) of Bisplinghoff, Ashley & Halfman (flutter_model.hpp) in the
// structural time τ = ω_α t, x = (h/b, α), h down, α nose-up:
//   M_s x'' + K x = f,   M_s = [[1, x_α], [x_α, r_α²]],  K = diag(σ², r_α²),
//   f = U_r²/(π μ) (−C_up, 2 C_M),                                         (3)
// C_up the upward force coefficient per q∞c and C_M the nose-up moment about
// the elastic axis per q∞c², both perturbations from the mean flow's (the
// springs hold the mean loads at x = 0). (3) is Eq. (1)'s U_r²/(2πμ) A x with
// A's rows −L/(q∞ b) = −2 C_up and M/(q∞ b²) = 4 C_M. Structural damping g
// is hysteretic (a complex stiffness): it has no time-domain form, so the
// time domain takes g = 0 only.
//
// Time integration: the first-order system (x, v = x') by the flow's BDF
// (moving_grid.hpp: c_new y^{n+1} − c_n y^n + c_old y^{n−1} = y'^{n+1}), so
//   v^{n+1} = c_new x^{n+1} + r_x,   r_x = −c_n x^n + c_old x^{n−1},
//   (c_new² M_s + K) x^{n+1} = f^{n+1} − M_s (c_new r_x + r_v),  r_v = −c_n v^n + c_old v^{n−1}.
// Flow and structure on the same BDF2 make the coupled linearized system one
// linear ODE integrated by BDF2: each of its eigenvalues λ maps to the
// discrete one of bdf2_image (below), which is what a free response shows.
#pragma once

#include <Eigen/Dense>

#include <complex>

#include "mesh/moving_grid.hpp"
#include "solvers/flutter_model.hpp"

namespace sdeu {

struct SectionHistory {
  Eigen::Vector2d x = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero();         // level n
  Eigen::Vector2d x_old = Eigen::Vector2d::Zero(), v_old = Eigen::Vector2d::Zero(); // level n − 1
};

// f of Eq. (3) at reduced speed U_r = U/(b ω_α)
Eigen::Vector2d section_forcing(const TypicalSection &s, double reduced_speed, double C_up, double C_M);

// x^{n+1} of the BDF step (bdf in τ units) under the load f^{n+1}
Eigen::Vector2d section_bdf_step(const TypicalSection &s, const BdfCoefficients &bdf, const SectionHistory &h,
                                 const Eigen::Vector2d &f);
// v^{n+1} = c_new x^{n+1} + r_x
Eigen::Vector2d section_bdf_velocity(const BdfCoefficients &bdf, const SectionHistory &h, const Eigen::Vector2d &x_new);
// the history after the step
void section_advance(SectionHistory *h, const Eigen::Vector2d &x_new, const Eigen::Vector2d &v_new);

// The eigenvalue BDF2 shows for y' = λy at step dt: ln(z)/dt with z the
// principal root of (3 − 4/z + 1/z²)/(2 dt) = λ, z = 1/(2 − √(1 + 2λ dt));
// λ + O(λ³dt²): on an oscillation λ = iω a small numerical damping.
std::complex<double> bdf2_image(std::complex<double> lambda, double dt);

} // namespace sdeu
