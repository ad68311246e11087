// Globalization of inexact Newton for R(q) = 0 under pseudo-transient
// continuation (PTC): the line search on a merit function and the CFL law.
// Written on flat vectors and callbacks, so the steady solve (2D and 3D) and
// the dual-time inner Newton of the time domain share it.
//
// The step solves (D + J) Δq = −R with D = V/Δτ (zero for the dual-time
// inner Newton, whose V/Δt sits in R*). The merit is the residual of that
// implicit pseudo-time step,
//
//   φ(ω) = ‖R(q + ω Δq) + ω D Δq‖,   φ(0) = ‖R(q)‖,   dφ²/dω(0) = 2 Rᵀ(D + J)Δq,
//
// (Kelley & Keyes 1998; the "unsteady residual" of NASA's HANIM, Pandya et
// al. 2016): at small CFL it is the backward-Euler residual, so a physical
// transient that lifts ‖R‖ (a shock moving to its place) is accepted; as the
// CFL grows D → 0 and φ becomes ‖R‖, so the end is Newton's method with a
// residual line search. Backtracking is Armijo's on φ² with quadratic
// interpolation (Dennis & Schnabel 1983, §6.3).
//
// The CFL law: after a full step switched evolution relaxation (Mulder & van
// Leer 1985), CFL_ref (‖R_ref‖/‖R_n‖)^p, or geometric growth (×`growth`, the
// exponential CFL of ADflow's ANK and FUN3D's NK) if that is more, so the
// CFL recovers after damped steps even while ‖R‖ stalls; at most ×10 a
// step. A step the line search cut lowers the CFL to ω times its value (the
// linear model held to ω of the step) and restarts the SER from there
// (CFL_ref, R_ref: the SER from the start would lift it straight back to
// where the model failed); a step the positivity guard limited holds it.
// Past 0.7 of the CFL at which the last cut happened the CFL grows by 25 %
// a step at most, until ‖R‖ has fallen tenfold since that cut: on shocked
// cases the ×2 ramp otherwise ran into the failing CFL again every few
// steps, each time wasting a step at ω ≈ 0.1 and restarting from a tenth.
#pragma once

#include <petscksp.h>

#include <functional>
#include <vector>

namespace sdeu {

struct LineSearchOptions {
  int max_cuts = 8;          // backtracking steps before the direction is rejected
  double armijo = 1e-4;      // sufficient decrease: φ² ≤ φ0² + c ω g'(0)
  double shrink_min = 0.1;   // each cut keeps ω within [min, max] times the last
  double shrink_max = 0.5;
};

// φ at ω (the trial state q + ω Δq); +∞ for a domain error (an unphysical
// trial state or a non-finite residual).
using MeritFunction = std::function<PetscErrorCode(double omega, double *phi)>;

struct LineSearchResult {
  double omega = 0.0, phi = 0.0;
  int cuts = 0;          // backtracking steps taken
  bool accepted = false; // false: no ω met the decrease condition
};

// Backtracking from ω0 (≤ 1, the positivity guard's value) with φ0 = φ(0)
// and slope g'(0) = dφ²/dω at 0 (negative for a descent direction). On
// return the merit function was called last at res->omega when accepted.
PetscErrorCode merit_line_search(const LineSearchOptions &o, double omega0, double phi0, double slope,
                                 const MeritFunction &phi, LineSearchResult *res);

// What the solved linear step promises, from the KSP's operator A = D + J
// (whatever A is: an assembled matrix or a shell wrapping it).
struct LinearStep {
  double slope = 0.0;        // g'(0) = dφ²/dω at 0 = 2 Rᵀ A Δq
  double achieved = 0.0;     // ‖A Δq + R‖/‖R‖: the linear residual the KSP reached
  double newton_model = 0.0; // ‖J Δq + R‖/‖R‖: ‖R(q + Δq)‖/‖R‖ the linearisation predicts
  double eta = 0.0;          // the KSP's relative tolerance (forcing term)
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  std::vector<double> Ddq;   // D Δq, D = diag(d_c) I per cell of nv unknowns
};

// After KSPSolve(ksp, −R, x): fills `step` (one product with the operator).
// `diag` may be null (D = 0). R may be longer than x's rows (the ghost rows
// of a rank's part, zero); the sums are over the KSP's ranks.
PetscErrorCode linear_step_model(KSP ksp, Vec x, const std::vector<double> &R, const PetscScalar *diag, int nv,
                                 LinearStep *step);

// φ(ω) = ‖R_trial + ω D Δq‖ from the trial residual; the sum over the ranks
// of `comm` (ghost rows zero) on a distributed problem.
double pseudo_time_merit(const std::vector<double> &R_trial, double omega, const std::vector<double> &Ddq,
                         MPI_Comm comm = MPI_COMM_SELF);

enum class StepLimit { Full, Positivity, LineSearch, Rejected };
const char *step_limit_name(StepLimit s);

struct CflOptions {
  double initial = 10.0, max = 1e12;
  double exponent = 1.5;   // SER exponent p
  double growth = 2.0;     // least growth per full step
  double max_growth = 10.0;// most growth per step
  double cut_floor = 0.1;  // a cut step leaves at least this fraction of the CFL
  double fail_growth = 1.25; // growth per step past 0.7 of the CFL of the last cut (0: no such limit)
};

class CflLaw {
public:
  CflLaw(const CflOptions &o, double r0) : o_(o), cfl_(o.initial), cfl_ref_(o.initial), r_ref_(r0) {}
  double cfl() const { return cfl_; }
  // after an accepted step: the limit that acted, ω, and ‖R_{n+1}‖
  void accepted(StepLimit limit, double omega, double r);
  // after a rejected direction at ‖R_n‖ = r
  void rejected(double r) { failed(r), restart(0.25 * cfl_, r); }

private:
  void restart(double cfl, double r) { cfl_ = cfl_ref_ = cfl, r_ref_ = r; }
  void failed(double r) { cfl_fail_ = cfl_, r_fail_ = r; }
  CflOptions o_;
  double cfl_, cfl_ref_, r_ref_;
  double cfl_fail_ = 0.0, r_fail_ = 0.0; // the CFL of the last cut step and ‖R‖ then
};

} // namespace sdeu
