// The complex linear systems of a frequency sweep,
//
//   A(ω) q̃ = b,   A(ω) = ∂R/∂q + iω V,
//
// solved by a PETSc KSP (prefix -lfd_; FGMRES + sdeu's block ILU(k) by default, any KSP/PC
// from options, direct LU via -lfd_pc_type lu -lfd_pc_factor_mat_solver_type
// umfpack|mumps). ∂R/∂q is assembled once. The Krylov operator applies it
// in real arithmetic (jacobian/shifted_operator.hpp); the preconditioning
// matrix is ∂R/∂q itself, the first-order Jacobian, or ∂R/∂q lumped onto the
// compact stencil, plus iωV: sdeu's block ILU adds iωV in its factorization,
// a PETSc preconditioner gets it on the diagonal of the assembled complex
// matrix in place at each frequency.
//
// Reuse of the preconditioner (-lfd_reuse):
//   none      : rebuilt for every solve (every mode, every frequency; with
//               -lfd_stack_modes the modes of a frequency are one solve)
//   frequency : built once per frequency, shared by all modes there
//   sweep     : built at the first frequency and kept across frequencies as
//               long as it pays: a factor from a nearby ω is a good
//               preconditioner for A(ω'), but less good than a fresh one
//
// A PC reused from another frequency gets at most N iterations; past that it
// is rebuilt at the current frequency and the solve continues from where it
// stopped. N is -lfd_reuse_max_its, or by default the break-even count: the
// iterations of the last solve with a fresh PC plus the PC set-up time in
// iterations (a cheap ILU is rebuilt almost every frequency, an expensive
// factorization is kept long). With the break-even count a reused PC is
// also given up early: from its 4th iteration on, when its best residual so
// far (relative to the solve's initial one) lags behind the last fresh
// solve's residual history run at the break-even pace (fresh iterations per
// break-even count), it cannot reach the tolerance within N. That bound
// looks at one solve; the sweep also looks ahead: at a new frequency the PC
// is rebuilt at once when the extra iterations it cost at the last frequency
// (over those at the frequency it was built at), paid again at each
// frequency still to come, would exceed its set-up time in iterations. A PC
// that degrades slowly with the distance in ω is then renewed before the
// last frequencies, not dragged to the end of the sweep.
//
// And the sweep remembers where reuse stopped paying: the smallest distance
// |Δs| (s = ρ + iω) between a PC's shift and a shift where it had to be
// given up. A PC is not tried again at half that distance or farther from
// its shift: it is rebuilt at once. On grids where a fresh ILU is cheaper than the
// iterations a reused one costs (the C-grids), `sweep` then probes reuse
// once, loses a few iterations, and builds a PC per frequency from there
// on, as `frequency` does; where reuse pays it is never given up and the
// distance is never set.
//
// Each solve starts from the minimal-residual combination of the solutions
// found so far (precond/solution_space_guess.hpp, -lfd_guess_basis).
//
// Every solution is checked by its true residual ‖b − A q̃‖/‖b‖, not the
// Krylov estimate.
//
// Pseudo-time marching (the paper's method, a baseline): with a second
// matrix P = ∂R₁/∂q + V/Δτ (first-order Jacobian plus the local pseudo time
// step), the default solver becomes Richardson iteration preconditioned by
// one symmetric block Gauss–Seidel sweep of P(ω) = P + iωV: implicit
// LU-SSOR pseudo-time stepping of V dq̃/dτ = −(A q̃ − b) to the same
// tolerance.
#pragma once

#include <petscksp.h>

#include "jacobian/shifted_operator.hpp"
#include "precond/block_ilu.hpp"
#include "precond/solution_space_guess.hpp"

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sdeu {

enum class ReusePolicy { None, Frequency, Sweep };
ReusePolicy parse_reuse_policy(const std::string &s);
const char *reuse_policy_name(ReusePolicy p);

struct SweepSolverOptions {
  ReusePolicy policy = ReusePolicy::Sweep;
  int rebuild_iterations = 0; // 0: the break-even count
  // ‖b − A q̃‖/‖b‖. 1e-5 leaves the loads an iteration error of about 1e-5
  // (1e-4 reaches 1e-4 at times; tests/cli/lfd_vs_steady.sh checks < 1e-4):
  // a hundredth of the tightest verification tolerance (0.1 %), far below
  // the discretization error.
  double rtol = 1e-5;
  int guess_basis = 10; // solutions kept for the initial guess (0: start from zero)
  // sdeu's block ILU (the default PC): fill level and cell ordering, unless
  // -lfd_pc_factor_levels / -lfd_pc_factor_mat_ordering_type say otherwise
  // (the options of PETSc's ILU, which -lfd_pc_type ilu selects instead)
  int bilu_levels = 2;
  std::string bilu_ordering = "natural"; // a PETSc MatOrderingType
  IluStorage bilu_storage = IluStorage::Single; // how the factors are stored (block_ilu.hpp)
  double bilu_relax = 0.0; // relaxed modified ILU: ω of the dropped fill onto the diagonal (block_ilu.hpp)
  double bilu_drop = 0.0;  // block dropping of small fill: τ (BlockIlu::set_drop_tolerance; 0: none)
  // the modes of a frequency in one stacked system (solve_modes); off by
  // default: each mode starts from the solutions of the modes before it.
  // The C-grid case files stack (bench/run_bench.py, table "Modes stacked
  // or one by one": at or below one by one there)
  bool stack_modes = false;
  // the Krylov operator's J stored as float (-lfd_operator_precision single,
  // ShiftedOperator::set_single_precision); the true residual of every
  // solution is still taken with J in double, or with sdeu's block ILU,
  // which lets J in double go, with J as float plus its bfloat16 residue
  // (2⁻³² relative per entry)
  bool single_operator = false;
  // The block ILU's real-shifted factors (-lfd_ilu_real_below K, in ω here:
  // ω_K; lfd_solver converts): at a frequency 0 < ω ≤ real_below_omega,
  // with 5×5 bfloat16 factors, P = ILU(J + ωV), real, instead of
  // ILU(J + iωV). J + ωV keeps the shift's size and its place on the
  // diagonal; it is the closer to J + iωV the smaller ωV is against J, and
  // its factors are real: stored as 25 values a block instead of 50, and
  // solved on the real and imaginary parts at once with half the arithmetic
  // (BlockIlu::real_factors), so each preconditioner application and the
  // factorization stream half the bytes. LANN paper grid, iterations
  // complex / real: k 0.102 52 / 55, 0.204 49 / 57, 0.4 43 / 61, 0.6 44 / 67,
  // 1 36 / 72 (bench/results/lann_kernels.md). −1: never; at ω = 0 the
  // 5×5 bfloat16 factors are real anyway and always stored so. Without
  // sdeu's block ILU, or with other blocks or factors, it does not apply:
  // a note says so and it is ignored (as a case file's other ILU options).
  double real_below_omega = -1.0;
  double real_below_k = 0.0; // the option's value, k_red (for the description)
};

struct SolveStats {
  int iterations = 0;
  double true_residual = 0.0;
  double guess_residual = 1.0; // ‖b − A x0‖/‖b‖ of the initial guess
  bool preconditioner_built = false;
  bool reuse_abandoned = false; // a PC from another frequency tried and given up in this solve
  bool ilu_fallback = false;    // the block ILU refactored in double after its single/bfloat16 factors failed
  bool operator_fallback = false; // the single-precision operator gave way to J in double (true residual above the tolerance)
  bool real_preconditioner = false; // the block ILU's factors were real (ω = 0, or real-shifted: real_below_omega)
  bool real_fallback = false;       // real-shifted factors that failed, replaced by those of J + iωV
  double seconds_pc = 0.0, seconds_ksp = 0.0;
};

class FrequencySweepSolver {
public:
  FrequencySweepSolver() = default;
  FrequencySweepSolver(const FrequencySweepSolver &) = delete;
  FrequencySweepSolver &operator=(const FrequencySweepSolver &) = delete;
  ~FrequencySweepSolver();

  // J: ∂R/∂q in real blocks (the operator); P1: the real part of the
  // preconditioning matrix when it is not J (the first-order Jacobian, or J
  // compressed onto the compact stencil; empty: J itself); p_diag: a real
  // per-cell diagonal added to the preconditioning matrix (V/Δτ of the
  // pseudo-time marching; empty: none); volume: V per cell. With
  // `pseudo_time` the solver is the pseudo-time Richardson iteration
  // described above, otherwise FGMRES + the block ILU of P(ω) (or the PETSc
  // preconditioner -lfd_pc_type names, on the assembled P(ω)). `lump`, when
  // not empty: P1 is a pattern only, whose values are J's blocks lumped by
  // this map (J compressed onto the compact stencil: compact_map); the block
  // ILU then factors them from J directly, with no copy. `rank_one`: the
  // far-field vortex's term of ∂R/∂q (vortex_coupling.hpp), applied in the
  // operator's product, left out of every preconditioning matrix.
  // `halo`, on more than one rank: J and P1 hold the owned rows of the
  // rank's part (leading_rows), columns in its local cells (ghosts
  // included), p_diag and volume its owned cells, rank_one its owned rows.
  // The operator exchanges the ghosts (shifted_operator.hpp); a PETSc
  // preconditioner gets the distributed (MPIBAIJ) matrix; sdeu's block ILU is
  // block Jacobi: each rank factors its diagonal block (square_part), the
  // couplings to other ranks' cells left out.
  PetscErrorCode setup(MPI_Comm comm, BlockCsr J, BlockCsr P1, const std::vector<double> &p_diag,
                       const std::vector<double> &volume, const SweepSolverOptions &o, bool pseudo_time = false,
                       std::vector<int> lump = {}, RankOneTerm rank_one = {}, std::shared_ptr<const Halo> halo = {});
  // frequencies_left: the frequencies still to come in the sweep, this one
  // included (0: unknown, no look-ahead)
  PetscErrorCode set_frequency(double omega, int frequencies_left = 0);
  // A(s) = ∂R/∂q + sV at a complex Laplace variable s = rho + i omega (the
  // flutter eigenproblem, solvers/lfd_laplace.hpp); the reuse policy treats
  // a change of s as a change of frequency. set_frequency is rho = 0.
  PetscErrorCode set_shift(double rho, double omega, int frequencies_left = 0);
  PetscErrorCode solve(Vec b, Vec x, SolveStats *stats);
  // The m modes of the frequency, A(ω) x_r = b_r. With sdeu's block ILU they
  // are stacked into one system of m·n unknowns (each right-hand side scaled
  // to norm 1) and solved by one Krylov iteration, so every iteration streams
  // the ILU factors once for all modes (the triangular solves are bound by
  // memory bandwidth). Every mode's own true residual is
  // checked; stats[r].iterations are the stacked solve's. Otherwise (a PETSc
  // PC, the pseudo-time marching) the modes are solved one after another.
  PetscErrorCode solve_modes(int m, const Vec *b, Vec *x, SolveStats *stats);
  PetscErrorCode create_vectors(Vec *x, Vec *b) const;
  std::string description() const { return description_; }

  // the PCSHELL callbacks of the block ILU
  PetscErrorCode factor_block_ilu();
  PetscErrorCode refactor_block_ilu(SolveStats *s); // a fallback's factorization here, its time in s
  PetscErrorCode apply_block_ilu(Vec x, Vec y) const;

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  ShiftedOperator op_;             // A(ω), the Krylov operator
  BlockCsr P1_;                    // the preconditioning matrix if not J (first-order or compact Jacobian)
  std::vector<int> lump_;          // J's entry k goes to P1_'s entry lump_[k] (empty: P1_ has its values)
  const BlockCsr &pc_csr() const { return own_pc_matrix_ ? P1_ : op_.matrix(); }
  std::vector<double> volume_;
  bool use_bilu_ = false;
  BlockIlu bilu_;
  Mat pc_mat_ = nullptr;           // assembled preconditioning matrix (PETSc PCs), + iω V on its diagonal
  Mat pc_matrix() const { return pc_mat_ ? pc_mat_ : op_.shifted(); }
  double pc_mat_omega_ = 0.0, pc_mat_rho_ = 0.0; // the shift ρ + iω now in pc_mat_'s diagonal
  Vec iV_ = nullptr, r_ = nullptr; // i·V on the diagonal; residual work vector
  KSP ksp_ = nullptr;
  SweepSolverOptions opt_;
  // the block ILU's symbolic set-up, kept for the fallback to double factors
  int bilu_fill_ = 0;
  std::vector<int> bilu_perm_;
  bool stale_ = true, new_frequency_ = true;
  double omega_ = 0.0, pc_omega_ = -1.0; // current frequency, and the one the PC was built at
  double rho_ = 0.0, pc_rho_ = 0.0;      // the real parts of those shifts (0 at real frequencies)
  PetscInt max_its_ = 0; // the KSP's own limit (from options)
  // last solve with a PC built at its own frequency: iterations, seconds per
  // iteration; and the last PC set-up time (for the break-even count)
  int fresh_its_ = -1;
  // iterations at the current frequency, at the one the PC was built at, and
  // the excess of the last frequency over that (the look-ahead above)
  int freq_its_ = 0, built_freq_its_ = -1, last_excess_ = 0;
  // the sweep's last frequency (set_shift with frequencies_left 1): no later
  // solve starts from its solutions, so they are not kept for the guesses
  // (each would cost a product with J and three vectors)
  bool last_frequency_ = false;
  PetscErrorCode solve_one(Vec b, Vec x, SolveStats *stats, bool keep);
  bool freq_built_ = false, freq_rebuilt_ = false; // PC built at the start of / during this frequency
  double seconds_per_it_ = 0.0, seconds_setup_ = 0.0;
  PetscInt reuse_limit() const;
  // the memory of reuse (above): the smallest shift distance at which a
  // reused PC was given up (infinite: never)
  double reuse_fail_distance_ = HUGE_VAL;
  double pc_distance() const;
  bool real_shifted() const; // the block ILU factors J + ωV at this frequency (SweepSolverOptions::real_below_omega)
  // the early give-up of a reused PC: the last fresh solve's residuals
  // relative to its initial one, and the state of the reused solve running
  std::vector<double> fresh_history_, history_;
  bool probing_ = false;
  PetscInt probe_limit_ = 0;
  double probe_r0_ = 0.0, probe_best_ = 0.0;
  PetscErrorCode watch_convergence(KSP ksp);
  PetscErrorCode convergence_step(PetscInt it, PetscReal rnorm, KSPConvergedReason *reason);
  friend PetscErrorCode sweep_converged(KSP, PetscInt, PetscReal, KSPConvergedReason *, void *);
  PetscErrorCode iterate(KSP ksp, Mat A, Mat P, Vec b, Vec x, bool nonzero,
                         const std::function<PetscErrorCode(double *)> &true_residual, SolveStats *s);
  PetscErrorCode create_stacked(int m);
  PetscErrorCode use_block_ilu(KSP ksp);
  PetscErrorCode solve_stacked(int m, const Vec *b, Vec *x, SolveStats *s);
  int stacked_m_ = 0;                // modes stacked (0: not yet)
  Mat stacked_op_ = nullptr;         // A(ω) on m stacked vectors
  KSP stacked_ksp_ = nullptr;
  Vec stacked_b_ = nullptr, stacked_x_ = nullptr;
  std::string pc_name_;
  SolutionSpaceGuess guess_;
  PetscLogEvent ev_pc_ = 0, ev_solve_ = 0, ev_guess_ = 0;
  std::string description_;
  bool own_pc_matrix_ = false;
  std::shared_ptr<const Halo> halo_; // more than one rank: this rank's part's halo
};

} // namespace sdeu
