// One physical step of the BDF2 dual time stepping (unsteady_solver.hpp):
// Newton–Krylov on the steady problem of the step,
//
//   R*(q) = c_new V^{n+1} q + src + R(q; x^{n+1}, G^{n+1}) = 0,
//   src = −c_n V^n q^n + c_old V^{n−1} q^{n−1},
//
// with the exact Jacobian of R plus c_new V^{n+1} on the diagonal blocks and
// the steady solve's line search on ‖R*‖ (newton_globalization.hpp). Shared
// by the forced motion (solve_unsteady) and the aeroelastic free response
// (aeroelastic_solver.hpp), which solves a step several times on the grids of
// successive structural iterates.
#pragma once

#include <petscksp.h>

#include <vector>

#include "mesh/moving_grid.hpp"
#include "solvers/flow_problem.hpp"

namespace sdeu {

struct InnerTolerance {
  double rtol = 1e-8;  // on ‖R*‖ relative to the reference (the step's start)
  double atol = 1e-13; // absolute; raised to the round-off floor of R*
  int max_it = 20;
};

struct DualStepStats {
  int newton = 0, linear = 0;
  double r0 = 0.0;   // ‖R*‖ at the starting guess
  double r = 0.0;    // ‖R*‖ at the end
  double atol = 0.0; // the absolute tolerance used (the floor included)
  // how far from its tolerance the step ended (≤ 1: converged)
  double excess(double rtol, double r_ref) const;
};

// src = −c_n V^n q^n + c_old V^{n−1} q^{n−1} (nv unknowns per cell)
std::vector<double> bdf_source(const BdfCoefficients &bdf, int nv, const std::vector<double> &V,
                               const std::vector<double> &V_old, const std::vector<double> &q,
                               const std::vector<double> &q_old);

// Metrics of the new level X_new with the BDF grid fluxes of the step from X
// (moving_grid.hpp: the discrete GCL); dV: the volumes the faces swept in
// this step (the dV_prev of the next).
Geometry<double> step_geometry(const Connectivity &conn, bool bdf2, double dt, const std::vector<double> &X,
                               const std::vector<double> &X_new, const std::vector<double> &dV_prev,
                               std::vector<double> *dV);

// When the inner linear solves refactor their preconditioner.
struct InnerFactorReuse {
  // The ILU is refactored every pc_lag inner Newton iterations (counted
  // across time steps) and whenever the BDF coefficient changes; in between
  // the Krylov solver keeps the exact, freshly assembled Jacobian as its
  // operator, preconditioned by the older factors (a lagged preconditioner
  // changes the linear iterations, not the Newton iteration). 1: a new
  // factorization at every Newton iteration. Default 1000: on the coarse
  // LANN grid (25 600 cells, a period of 32 steps) the factors of the first
  // BDF2 step serve the whole run: the harmonics are those of a
  // factorization per iteration to 3e-11, with 2 factorizations instead of
  // 109 and 1.5x the Krylov iterations, 2.2x less time
  // (bench/results/lann_m082/timedomain.txt); a failed Krylov solve
  // refactors anyway.
  int pc_lag = 1000;
  // the Krylov operator: false, the exact Jacobian at the current iterate
  // (Newton); true, the Jacobian of the factors (a chord iteration: no
  // assembly between factorizations; it converges linearly, at a rate set by
  // how much the Jacobian changed, which a small amplitude keeps small)
  bool lagged_operator = false;
};

template <int D> class DualTimeStepSolver {
public:
  // the KSP (prefix unsteady_: GMRES(60) + ILU(1) unless the options say
  // otherwise; on a rank's part of a distributed problem block Jacobi with
  // ILU(1) per rank) and the Jacobian matrix of the problem. p: the whole
  // problem, or a rank's part (parallel/distributed_problem.hpp): the
  // geometries, sources and states of solve() are then the rank's local
  // cells and faces, ghosts included, and the factor reuse is per rank.
  PetscErrorCode setup(MPI_Comm comm, const FlowProblem<D> &p, const InnerFactorReuse &reuse = {});
  int pc_setups() const { return pc_setups_; }
  int jacobian_assemblies() const { return assemblies_; }
  PetscErrorCode destroy();
  // Solves R*(q) = 0 on the geometry g (volumes, grid fluxes of the new
  // level) from the guess *q. r_ref > 0: the relative tolerance is on
  // ‖R*‖/r_ref (a step solved again on a corrected grid keeps the reference
  // of its first solve); otherwise on ‖R*‖ of the guess. step: the time
  // step's number, for messages.
  PetscErrorCode solve(const Geometry<double> &g, double c_new, const std::vector<double> &src,
                       const InnerTolerance &tol, double r_ref, int step, std::vector<double> *q, DualStepStats *st);

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  const FlowProblem<D> *p_ = nullptr;
  KSP ksp_ = nullptr;
  Mat A_ = nullptr, Op_ = nullptr;
  Vec b_ = nullptr, x_ = nullptr;
  InnerFactorReuse reuse_;
  int since_pc_ = 0;         // inner iterations since the last factorization
  double c_new_pc_ = 0.0;    // the BDF coefficient of the factored matrix
  int pc_setups_ = 0, assemblies_ = 0;
  bool sub_defaults_ = true; // false: block Jacobi's per-rank defaults are still to be set
  PetscLogEvent ev_residual_ = 0, ev_assembly_ = 0, ev_ksp_ = 0;
};

} // namespace sdeu
