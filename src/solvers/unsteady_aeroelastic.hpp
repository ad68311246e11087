// The aeroelastic free response: the typical section
// (flutter_time_integration.hpp) coupled to the nonlinear time domain
// (unsteady_solver.hpp), from an initial pitch and/or plunge at rest in the
// mean flow, released at t = 0.
//
// Units: the flow's (a∞ = 1, c_ref = the chord c, b = c/2). The speed index V
// and the free stream fix the structure's time scale: U_r = V √μ and
//   ω_α = U∞ / (b U_r) = 2 M∞ / (c_ref V √μ),
// so k_α = ω_α c/U∞ = 2/U_r; a "period" is 2π/ω_α.
//
// The wall moves rigidly with the structure, the grid by the lfd's pitch and
// plunge grid perturbations about the elastic axis x/c = (1 + a)/2
// (motion_modes.hpp: blended to zero at the decay radius, or the whole grid
// rigid; -lfd_deformation / -lfd_decay_radius, the same fields as the GAFs of
// `sdeu flutter`): X = X̄ + ξ x̃_plunge + α x̃_pitch, ξ = −(h/b)/2 (plunge per
// chord up, h per semichord down). The time-domain and frequency-domain
// grids are then the same linear map of the structural state, and the
// coupled response at small amplitude is the linearization p-k solves.
//
// Strong coupling in each physical step (Gauss–Seidel fixed point on the two
// structural DOFs, with Aitken relaxation): from the predictor x^{n+1,0}, the
// structural step under the loads extrapolated 2f^n − f^{n−1}, each
// iteration k moves the grid to x^{n+1,k}, solves the flow's dual-time
// problem on it (unsteady_dual_step.hpp; from the last iterate's flow, the
// relative tolerance on the step's first ‖R*‖), integrates the loads and
// solves the structural BDF step for x̂; x^{n+1,k+1} = x^{n+1,k} + ω_k (x̂ − x^{n+1,k});
// it stops when
// ‖x̂ − x^{n+1,k}‖∞ ≤ coupling_tol × the largest ‖x‖∞ so far, and
// x^{n+1,k} (the state the flow was solved on) is the step's. The map's
// contraction factor is the added-mass ratio of the step, small for μ ≫ 1
// (reported: the largest ratio of successive changes).
#pragma once

#include <petscksp.h>

#include <functional>
#include <vector>

#include "mesh/motion_modes.hpp"
#include "solvers/flow_problem.hpp"
#include "solvers/flutter_model.hpp"
#include "solvers/flutter_response_fit.hpp"
#include "solvers/unsteady_dual_step.hpp"

namespace sdeu {

struct AeroelasticOptions {
  TypicalSection section;
  double speed_index = 1.0;            // V = U/(b ω_α √μ)
  double initial_pitch = 0.0;          // α(0), radians
  double initial_plunge = 0.0;         // h(0)/b (down)
  int periods = 10, steps_per_period = 64; // of 2π/ω_α
  InnerTolerance inner;
  InnerFactorReuse reuse; // -unsteady_pc_lag, -unsteady_operator
  double coupling_tol = 1e-7;
  int coupling_max_it = 30;
  bool coupling_aitken = true; // Aitken relaxation of the fixed point
  double fit_start = 1.0; // periods: the fit of the response starts here
  DeformationOptions deformation;
  bool quiet = false;
};

struct AeroelasticResult {
  double omega_alpha = 0.0, dt = 0.0, reduced_speed = 0.0;
  // per sample (t = 0 first): time, h/b, α (rad), C_up and C_M about the
  // elastic axis (perturbations from the mean flow's), C_L, coupling iterations
  std::vector<double> t, h, alpha, C_up, C_M, CL;
  std::vector<int> coupling_iterations;
  // the fits of α(t) and h(t) from fit_start on: t in units of 1/ω_α
  // (growth = Re p, frequency = ω/ω_α, as the p-k eigenvalue p)
  std::vector<DampedMode> alpha_modes, h_modes;
  int steps = 0, newton_iterations = 0, linear_iterations = 0, unconverged_steps = 0;
  int coupling_total = 0, coupling_worst = 0, uncoupled_steps = 0; // steps short of coupling_tol
  double worst_contraction = 0.0, worst_coupling_change = 0.0, worst_inner_excess = 0.0;
  double CL_mean = 0.0, CM_mean = 0.0, wall_seconds = 0.0;
};

// Throws std::invalid_argument naming the option when the options cannot
// give a free response (hysteretic damping, V ≤ 0, nothing released, the fit
// window after the end).
void check_aeroelastic_options(const AeroelasticOptions &o);

// 2D only (the typical section is a section)
PetscErrorCode solve_aeroelastic(MPI_Comm comm, const FlowProblem<2> &p, const std::vector<double> &qbar,
                                 const AeroelasticOptions &o, AeroelasticResult *res,
                                 const std::function<PetscErrorCode()> &after_setup = {});

} // namespace sdeu
