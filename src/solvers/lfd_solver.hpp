// The linear frequency-domain (small-disturbance Euler) solve, Eqs. 6–13 and
// 20–22 of Kreiselmaier & Laschka (2000) in discrete form: for each reduced
// frequency k and mode, one complex sparse system
//   (∂R/∂q + iωV) q̃ = −[∂R/∂x·x̃ + iω(∂R/∂ẋ·x̃ + (∂V/∂x·x̃) q̄)],  ω = k_red U∞/c,
// then the first-harmonic loads, surface pressure and generalized forces.
// Complex PETSc only.
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "jacobian/motion_sensitivity.hpp"
#include "mesh/mode_kinematics.hpp"
#include "mesh/motion_modes.hpp"
#include "parallel/halo.hpp"
#include "parallel/wall_part.hpp"
#include "precond/frequency_sweep_solver.hpp"
#include "solvers/flow_problem.hpp"

namespace sdeu {

using cplx = std::complex<double>;

struct LfdOptions {
  std::vector<double> k_red{0.1};
  std::vector<std::string> modes{"pitch"};
  double pitch_axis = 0.25, flap_hinge = 0.75;
  DeformationOptions deformation;
  bool frozen_limiter = false;
  SweepSolverOptions solver;
  bool pseudo_time = false;  // the paper's pseudo-time marching instead (baseline)
  // the matrix whose ILU (+ iωV) preconditions the Krylov solve: the exact
  // Jacobian, the first-order scheme's, or the exact one compressed onto the
  // compact stencil (compact_jacobian in jacobian/jacobian_csr.hpp)
  enum class PcMatrix { Exact, FirstOrder, Compact } pc_matrix = PcMatrix::Exact;
  double pseudo_cfl = 5.0;
  bool quiet = false;
};

struct LfdEntry {
  std::string mode;
  double k_red = 0.0;
  cplx CL, CD, CM;
  std::vector<cplx> cp;                 // per wall face (order of surface_pressure; on rank 0 only)
  std::vector<cplx> generalized_force;  // Q_ij for i over all modes, this mode j
  std::vector<cplx> field;              // q̃ per cell (kept only if asked; on rank 0 only)
  int linear_iterations = 0;
  double true_residual = 0.0, guess_residual = 1.0, wall_seconds = 0.0;
  bool preconditioner_built = false;
  bool reuse_abandoned = false; // a PC from another frequency was tried and given up (-lfd_reuse sweep)
  bool ilu_fallback = false;    // the block ILU refactored in double after its reduced-precision factors failed
  bool real_preconditioner = false; // solved with the block ILU's real factors (k = 0, or -lfd_ilu_real_below)
  bool real_fallback = false;       // real-shifted factors that failed, replaced by the complex ones
  bool operator_fallback = false; // the single-precision operator's rounding kept the true residual up: J in double from then on
};

struct LfdSummary {
  double seconds_assembly = 0.0, seconds_source = 0.0, seconds_total = 0.0;
  std::string solver;
  std::vector<double> cp_x, cp_y, cp_mean; // surface points and steady c_p
  // the modes and their grid perturbations x̃ (order of LfdOptions::modes),
  // for output that follows material points (wing sections)
  std::vector<MotionMode> modes;
  std::vector<std::vector<double>> grid_perturbation;
};

// What an lfd solve builds once, before any frequency: the modes, their grid
// perturbations x̃ and motion sources, the moment reference's motion, the
// GAF weights at the wall faces, and the solver with ∂R/∂q. solve_lfd sweeps
// real frequencies with it; the flutter eigenproblem (lfd_laplace.hpp)
// evaluates it at complex Laplace variables s.
struct LfdSystem {
  std::vector<MotionMode> modes;
  std::vector<std::vector<double>> dX; // x̃ per mode
  std::vector<MotionSource> source;
  std::vector<std::array<double, 3>> dref; // moment reference point per unit mode amplitude
  GafWeights gaf;
  FrequencySweepSolver solver;
  // on more than one rank: the halo of this rank's part. The sources and
  // the solver hold its owned rows; modes, x̃ and the GAF weights are global
  // (the grid is replicated); lfd_loads evaluates the loads on the rank's
  // wall faces (`wall`, a WallPart<D> of parallel/wall_part.hpp) and sums them.
  std::shared_ptr<const Halo> halo;
  std::shared_ptr<const WallPartBase> wall;
};

template <int D>
PetscErrorCode setup_lfd_system(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &qbar,
                                const LfdOptions &o, LfdSystem *sys, LfdSummary *summary,
                                const std::function<PetscErrorCode()> &after_setup = {});

// The right-hand side of mode j at s = rho + i omega (a real frequency:
// rho = 0): b = −[∂R/∂x·x̃ + s(∂R/∂ẋ·x̃ + (∂V/∂x·x̃) q̄)].
PetscErrorCode lfd_right_hand_side(const LfdSystem &sys, std::size_t j, double rho, double omega, Vec b);

// The first-harmonic loads of mode j's solution q̃ = x at s = rho + i omega:
// L̃ = ∂L/∂q q̃ + ∂L/∂x x̃ + s ∂L/∂ẋ x̃ (+ the mean load's work along the
// change of the virtual displacements, in phase with x̃). Fills CL, CD, CM,
// cp and generalized_force of e (Q_ij for i over all modes). On more than
// one rank: the loads and Q summed over the ranks' wall faces (on every
// rank), c_p gathered in the global wall-face order on rank 0 only.
template <int D>
PetscErrorCode lfd_loads(const FlowProblem<D> &p, const std::vector<double> &qbar, const LfdSystem &sys,
                         std::size_t j, double rho, double omega, Vec x, LfdEntry *e);

template <int D>
PetscErrorCode solve_lfd(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &qbar, const LfdOptions &o,
                         bool keep_fields, std::vector<LfdEntry> *out, LfdSummary *summary,
                         const std::function<PetscErrorCode()> &after_setup = {});

} // namespace sdeu
