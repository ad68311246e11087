// The nonlinear time-domain reference (the paper's FLM-Eu): the Euler
// equations on the moving, deforming grid x(t) = x̄ + a(t) x̃, a(t) = A sin ωt,
// marched by second-order backward differences (BDF2; the first step BDF1)
// with dual time stepping: every physical step is a steady problem
//
//   R*(q) = (3V^{n+1}q − 4V^n q^n + V^{n−1}q^{n−1})/(2Δt) + R(q; x^{n+1}, ẋ^{n+1}) = 0
//
// solved by Newton–Krylov with the same exact Jacobian (plus 3V^{n+1}/(2Δt)).
// The face grid fluxes are the BDF2 combination of the volumes the faces
// sweep between time levels, (3δV_f^{n+1} − δV_f^n)/(2Δt), so the discrete
// geometric conservation law holds: a free stream stays uniform on any
// grid motion (exactly in 2D, where δV_f is the exact swept area).
//
// Loads are Fourier-analysed over the last period: mean, first harmonics per
// unit amplitude in the frequency-domain convention (so they compare with
// `sdeu lfd` directly), and the change from the period before.
#pragma once

#include <petscksp.h>

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "mesh/motion_modes.hpp"
#include "solvers/flow_problem.hpp"
#include "solvers/unsteady_dual_step.hpp"

namespace sdeu {

struct UnsteadyOptions {
  std::string mode = "pitch";
  double k_red = 0.1;
  double amplitude = 1.0; // mode units (radians for pitch: the caller converts degrees)
  int periods = 3;           // periods marched (the least, with periodic_tol)
  double periodic_tol = 0.0; // > 0: go on until the first harmonics change by at most this over a period
  int max_periods = 50;      // the most periods marched with periodic_tol
  int steps_per_period = 64;
  double inner_rtol = 1e-8; // on ‖R*‖ relative to its value at the start of the step
  double inner_atol = 1e-13;
  int inner_max_it = 20;
  InnerFactorReuse reuse; // -unsteady_pc_lag, -unsteady_operator (unsteady_dual_step.hpp)
  int harmonics = 1;
  double pitch_axis = 0.25, flap_hinge = 0.75;
  DeformationOptions deformation;
  bool quiet = false;
};

struct UnsteadyResult {
  std::vector<double> t, a, CL, CD, CM;
  std::vector<std::complex<double>> CL_harmonics, CM_harmonics; // n = 1..harmonics, per unit amplitude^n
  std::complex<double> CL1, CM1;
  // surface pressure on the wall faces (order of surface_pressure): mean and
  // first harmonic per unit amplitude over the last period, at the mean
  // positions of the faces
  std::vector<double> cp_x, cp_y, cp_mean;
  std::vector<std::complex<double>> cp1;
  double CL_mean = 0.0, CM_mean = 0.0, periodicity_error = 0.0;
  int steps = 0, periods = 0, newton_iterations = 0, linear_iterations = 0, unconverged_steps = 0;
  int pc_setups = 0;           // ILU factorizations of the inner linear solves
  int jacobian_assemblies = 0;
  bool periodic = true; // false: periodic_tol was set and not reached within max_periods
  double wall_seconds = 0.0, worst_inner_ratio = 0.0;
  // largest ‖R*‖ at the end of a step over what its tolerance allows (≤ 1: every step converged)
  double worst_inner_excess = 0.0;
};

template <int D>
PetscErrorCode solve_unsteady(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &qbar,
                              const UnsteadyOptions &o, UnsteadyResult *res,
                              const std::function<PetscErrorCode()> &after_setup = {});

// Fourier coefficient (2/N) Σ f_k e^{−i n ω t_k} over the samples [first, last).
std::complex<double> fourier_coefficient(const std::vector<double> &t, const std::vector<double> &f, std::size_t first,
                                         std::size_t last, double omega, int n);

} // namespace sdeu
