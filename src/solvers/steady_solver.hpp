// Steady Euler by Newton–Krylov with pseudo-transient continuation.
//
//   (V/Δt_n + ∂R/∂q) Δq = −R(q_n),   q_{n+1} = q_n + ω Δq
//
// V/Δt per cell is the spectral radius over the CFL number. The
// globalization (newton_globalization.hpp): ω starts from a positivity
// guard (at most 50 % change of ρ and p) and is backtracked on the residual
// of the pseudo-time step, ‖R(q + ωΔq) + ω (V/Δt)Δq‖; the CFL grows by
// switched evolution relaxation (Mulder & van Leer 1985) or geometrically
// after full steps, restarts lower after a cut step, so the end is Newton's
// method on the exact Jacobian, converging quadratically. The solve starts
// on coarser grids (grid_sequencing.hpp) when the grid halves, so shocks
// reach their place there; after three steps the line search had to cut it
// goes on with a smoother limiter (ε × 125) until that problem is solved,
// then returns to the exact one (limiter continuation). A solve whose ‖R‖
// does not halve in 30 steps stops with a reason saying it stalled.
//
// The linear solver is a PETSc KSP with prefix -steady_: right-preconditioned
// GMRES on the exact Jacobian (BAIJ), ILU(1) of the first-order Jacobian as
// the preconditioner by default (-steady_jacobian exact: ILU of the exact one); any -steady_ksp_* / -steady_pc_* option
// applies, e.g. -steady_pc_type lu -steady_pc_factor_mat_solver_type umfpack.
#pragma once

#include <petscksp.h>

#include <functional>
#include <string>
#include <vector>

#include "jacobian/jacobian_assembly.hpp"
#include "solvers/flow_problem.hpp"
#include "solvers/newton_globalization.hpp"

namespace sdeu {

struct SteadyOptions {
  int max_it = 150; // the strong-shock cases need up to ~95 (bench/results/steady_robustness.md)
  double rtol = 1e-12;  // on ‖R‖/‖R_0‖
  double atol = 1e-15;  // on ‖R‖ (round-off floor)
  CflOptions cfl;
  LineSearchOptions line_search;
  bool steady_merit = false; // line search on ‖R‖ instead of the pseudo-time step's residual
  bool first_order_pc = true; // ILU of the first-order Jacobian preconditions GMRES on the exact one
  // with first_order_pc: that matrix from the exact one's pass, the Roe blocks
  // at the face states on the first-order stencil (-steady_jacobian
  // face_states), instead of a second pass at the cell states
  bool face_state_pc = false;
  bool quiet = false;
  bool monitor_detail = false;
  // limiter continuation: ε × smoothing³ (≤ 1: off) after smoothing_trigger
  // cut steps, until ‖R‖ ≤ smoothing_rtol ‖R_0‖; then the exact limiter
  double smoothing = 5.0;
  int smoothing_trigger = 3;
  double smoothing_rtol = 1e-3; // released earlier (1e-6) or later (1e-2): more steps at Mach 0.85-0.9 (bench/results/steady_robustness.md)
  int stall_window = 60; // stop when ‖R‖ has not halved over this many steps (0: never); 30 stopped Mach 0.9 cases that converge
  // grid sequencing (grid_sequencing.hpp): at most this many coarser grids,
  // each of at least sequence_min_cells, solved to sequence_rtol first
  int sequence_levels = 3;
  std::size_t sequence_min_cells = 1000;
  double sequence_rtol = 1e-3; // enough to place the shocks; the last coarse steps cost the most GMRES iterations
  int sequence_max_it = 150; // Newton steps on each coarse grid at most (Mach 0.9 needs ~80-115 there)
  // the initial CFL of the grid whose solve starts from the free stream (the
  // coarsest of the sequencing; < 0: cfl.initial). A solve started from an
  // interpolated solution keeps cfl.initial: on the NACA 64A010's 720 x 120
  // grid CFL 50 there took 18 + 31 steps on the two finest grids against 9 + 13
  // (case file cases/naca64a010_m0796.opts).
  double freestream_cfl_initial = -1.0;
  bool from_freestream = true; // q given to solve_steady is the free stream (not a restart)
};

struct CoarseLevel {
  std::size_t cells;
  int iterations, linear_iterations;
  double residual_ratio, seconds;
  bool converged;
};

struct SteadyIteration {
  int iteration;
  double residual, cfl, relaxation, seconds;
  int linear_iterations;
  double best_residual; // the least ‖R‖ so far
};

struct SteadyResult {
  bool converged = false;
  std::string reason;
  int iterations = 0, linear_iterations = 0;
  double r0 = 0.0, r = 0.0;
  double round_off_floor = 0.0; // ‖R‖ cannot fall below this (2 ε ‖Σ|F|‖)
  std::vector<SteadyIteration> history;
  double wall_seconds = 0.0, t_residual = 0.0, t_assembly = 0.0, t_pc_setup = 0.0, t_ksp = 0.0;
  std::string ksp_type, pc_type, mat_type;
  long worst_cell = -1; // cell of the largest residual at the end (diagnostics)
  std::vector<CoarseLevel> coarse; // grid sequencing, coarsest first
  int smoothed_steps = 0;          // Newton steps with the smoothed limiter (limiter continuation)
  // MPI: ranks, and the most owned and ghost cells of a rank (fine grid)
  int ranks = 1;
  std::size_t max_owned_cells = 0, max_ghost_cells = 0;
};

// `after_setup`, if given, runs once the solver has read its options (the
// command line checks then that no option went unused).
template <int D>
PetscErrorCode solve_steady(MPI_Comm comm, const FlowProblem<D> &p, const SteadyOptions &o, std::vector<double> &q,
                            SteadyResult *res, const std::function<PetscErrorCode()> &after_setup = {});

// PETSc's Jacobian test (SNESTestJacobian) at state q, for
// -steady_snes_test_jacobian (steady_jacobian_test.cpp).
template <int D> PetscErrorCode test_steady_jacobian(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &q);

// ‖R(q)‖₂ and, on a non-finite residual, the first offending cell.
template <int D> double residual_norm(const FlowProblem<D> &p, const double *q, std::vector<double> &R, long *bad_cell);

} // namespace sdeu
