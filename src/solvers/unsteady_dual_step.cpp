#include "solvers/unsteady_dual_step.hpp"

#include <algorithm>
#include <cmath>

#include "jacobian/jacobian_assembly.hpp"
#include "jacobian/rank_one_operator.hpp"
#include "parallel/block_jacobi_defaults.hpp"
#include "parallel/distributed_problem.hpp"
#include "solvers/newton_globalization.hpp"

namespace sdeu {

std::vector<double> bdf_source(const BdfCoefficients &bdf, int nv, const std::vector<double> &V,
                               const std::vector<double> &V_old, const std::vector<double> &q,
                               const std::vector<double> &q_old) {
  std::vector<double> src(q.size());
  for (std::size_t c = 0; c < V.size(); ++c)
    for (int m = 0; m < nv; ++m)
      src[nv * c + m] = -bdf.c_n * V[c] * q[nv * c + m] + bdf.c_old * V_old[c] * q_old[nv * c + m];
  return src;
}

Geometry<double> step_geometry(const Connectivity &conn, bool bdf2, double dt, const std::vector<double> &X,
                               const std::vector<double> &X_new, const std::vector<double> &dV_prev,
                               std::vector<double> *dV) {
  Geometry<double> g = compute_geometry(conn, X_new.data());
  *dV = swept_volumes(conn, X, X_new);
  bdf_grid_fluxes(bdf2, dt, *dV, dV_prev, &g.grid_flux);
  return g;
}

double DualStepStats::excess(double rtol, double r_ref) const { return std::min(r / (rtol * r_ref), r / atol); }

template <int D>
PetscErrorCode DualTimeStepSolver<D>::setup(MPI_Comm comm, const FlowProblem<D> &p, const InnerFactorReuse &reuse) {
  constexpr int NV = D + 2;
  PC pc;
  PetscClassId id;
  PetscFunctionBeginUser;
  PetscCheck(reuse.pc_lag >= 1, comm, PETSC_ERR_USER_INPUT, "-unsteady_pc_lag must be at least 1, got %d", reuse.pc_lag);
  comm_ = comm;
  p_ = &p;
  reuse_ = reuse;
  since_pc_ = reuse.pc_lag; // the first iteration factors
  c_new_pc_ = 0.0;
  pc_setups_ = assemblies_ = 0;
  PetscCall(PetscClassIdRegister("sdeu unsteady", &id));
  PetscCall(PetscLogEventRegister("UnstResidual", id, &ev_residual_));
  PetscCall(PetscLogEventRegister("UnstJacAssem", id, &ev_assembly_));
  PetscCall(PetscLogEventRegister("UnstKSPSolve", id, &ev_ksp_));
  PetscCall(KSPCreate(comm, &ksp_));
  PetscCall(KSPSetOptionsPrefix(ksp_, "unsteady_"));
  PetscCall(KSPSetType(ksp_, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp_, 60));
  PetscCall(KSPGetPC(ksp_, &pc));
  // on a rank's part: block Jacobi with that ILU(1) per rank
  // (block_jacobi_defaults.hpp; -unsteady_pc_type asm, -unsteady_sub_* choose others)
  if (p.halo) PetscCall(PCSetType(pc, PCBJACOBI));
  else {
    PetscCall(PCSetType(pc, PCILU));
    PetscCall(PCFactorSetLevels(pc, 1));
  }
  sub_defaults_ = !p.halo;
  PetscCall(KSPSetTolerances(ksp_, 1e-3, 1e-300, PETSC_DEFAULT, 500));
  PetscCall(KSPSetFromOptions(ksp_));
  PetscCall(create_flow_matrix(comm, p.conn, NV, "unsteady_", &A_, nullptr, p.halo ? &p.halo->numbering() : nullptr));
  // A + the far-field vortex's rank-one term (steady_solver.cpp)
  if (p.scheme.vortex.on) PetscCall(create_rank_one_operator(A_, &Op_));
  PetscCall(MatCreateVecs(A_, &x_, &b_));
  PetscFunctionReturn(0);
}

template <int D> PetscErrorCode DualTimeStepSolver<D>::destroy() {
  PetscFunctionBeginUser;
  PetscCall(VecDestroy(&x_));
  PetscCall(VecDestroy(&b_));
  PetscCall(MatDestroy(&Op_));
  PetscCall(MatDestroy(&A_));
  PetscCall(KSPDestroy(&ksp_));
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode DualTimeStepSolver<D>::solve(const Geometry<double> &g, double c_new, const std::vector<double> &src,
                                            const InnerTolerance &tol, double r_ref, int step, std::vector<double> *qp,
                                            DualStepStats *st) {
  constexpr int NV = D + 2;
  const FlowProblem<D> &p = *p_;
  std::vector<double> &q_new = *qp;
  PetscFunctionBeginUser;
  std::vector<double> R(q_new.size()), dq(q_new.size()), q_try(q_new.size());
  std::vector<PetscScalar> diag(p.conn.cells);
  for (std::size_t c = 0; c < p.conn.cells; ++c) diag[c] = c_new * g.volume[c];
  auto dual_residual = [&](const std::vector<double> &qq) {
    PetscCallAbort(comm_, PetscLogEventBegin(ev_residual_, 0, 0, 0, 0));
    residual<D>(p.conn, p.scheme, g, qq.data(), R.data());
    // the owned rows (all on one rank); the ghosts' partial rows are zeroed
    double s = 0.0;
    for (std::size_t c = 0; c < p.owned(); ++c)
      for (int m = 0; m < NV; ++m) {
        const std::size_t i = NV * c + m;
        R[i] += c_new * g.volume[c] * qq[i] + src[i];
        s += R[i] * R[i];
      }
    std::fill(R.begin() + long(p.owned() * NV), R.end(), 0.0);
    PetscCallAbort(comm_, PetscLogEventEnd(ev_residual_, 0, 0, 0, 0));
    return std::sqrt(sum_over_ranks<D>(p, s));
  };
  const double r0 = dual_residual(q_new);
  double r = r0;
  PetscCheck(std::isfinite(r0), comm_, PETSC_ERR_FP, "non-finite residual at time step %d", step);
  // round-off floor of R*: a few ulps of the flux terms and of the time term
  double time_term = 0.0;
  for (std::size_t c = 0; c < p.owned(); ++c)
    for (int m = 0; m < NV; ++m) time_term += std::pow(c_new * g.volume[c] * q_new[NV * c + m], 2);
  const double floor = 4.0 * 2.2e-16 * (std::sqrt(sum_over_ranks<D>(p, flux_magnitude_squared<D>(p, g, q_new.data()))) +
                                        std::sqrt(sum_over_ranks<D>(p, time_term)));
  const double atol = std::max(tol.atol, floor), ref = r_ref > 0.0 ? r_ref : r0;
  int newton = 0, lin = 0;
  bool refresh_next = false; // a chord step failed: factor afresh
  while (r > tol.rtol * ref && r > atol && newton < tol.max_it) {
    PetscScalar *bb;
    PetscInt n_own;
    PetscCall(VecGetLocalSize(b_, &n_own));
    PetscCall(VecGetArray(b_, &bb));
    for (PetscInt i = 0; i < n_own; ++i) bb[i] = -R[i];
    PetscCall(VecRestoreArray(b_, &bb));
    // the factors are those of an older Jacobian unless they are due (or the
    // time term's coefficient changed: BDF1 -> BDF2); a solve that fails
    // with old factors is repeated with fresh ones
    bool refresh = since_pc_ >= reuse_.pc_lag || c_new != c_new_pc_ || refresh_next;
    refresh_next = false;
    for (;;) {
      // the exact operator is assembled at q every iteration; the lagged one
      // (a chord Newton iteration) only with its factors
      if (!reuse_.lagged_operator || refresh) {
        PetscCall(PetscLogEventBegin(ev_assembly_, 0, 0, 0, 0));
        PetscCall(assemble_flow_jacobian<D>(p.conn, p.scheme, g, q_new.data(), diag.data(), A_));
        if (Op_) {
          RankOneTerm t = vortex_coupling<D>(p.conn, p.scheme, g, q_new.data());
          PetscCall(owned_rank_one<D>(p, &t));
          PetscCall(set_rank_one(Op_, t));
        }
        PetscCall(PetscLogEventEnd(ev_assembly_, 0, 0, 0, 0));
        PetscCall(KSPSetOperators(ksp_, Op_ ? Op_ : A_, A_));
        ++assemblies_;
      }
      PetscCall(KSPSetReusePreconditioner(ksp_, refresh ? PETSC_FALSE : PETSC_TRUE));
      if (!sub_defaults_) { // the first solve: the sub-solvers of block Jacobi exist after PCSetUp
        PC pc;
        PetscCall(KSPSetUp(ksp_));
        PetscCall(KSPGetPC(ksp_, &pc));
        PetscCall(PCSetUp(pc));
        PetscCall(block_jacobi_sub_defaults(pc, "unsteady_"));
        sub_defaults_ = true;
      }
      PetscCall(PetscLogEventBegin(ev_ksp_, 0, 0, 0, 0));
      PetscCall(KSPSolve(ksp_, b_, x_));
      PetscCall(PetscLogEventEnd(ev_ksp_, 0, 0, 0, 0));
      PetscInt its;
      PetscCall(KSPGetIterationNumber(ksp_, &its));
      lin += int(its);
      if (refresh) since_pc_ = 0, c_new_pc_ = c_new, ++pc_setups_;
      KSPConvergedReason reason;
      PetscCall(KSPGetConvergedReason(ksp_, &reason));
      if (reason > 0 || refresh) break;
      refresh = true;
    }
    ++since_pc_;
    const PetscScalar *xx;
    PetscCall(VecGetArrayRead(x_, &xx));
    for (PetscInt i = 0; i < n_own; ++i) dq[i] = PetscRealPart(xx[i]);
    PetscCall(VecRestoreArrayRead(x_, &xx));
    if (p.halo) PetscCall(p.halo->exchange(dq.data())); // q + w dq stays consistent on the ghosts
    // the steady solve's line search on ‖R*‖ (newton_globalization.hpp;
    // D = 0: the time term is in R*); the full step nearly always passes
    LinearStep step;
    PetscCall(linear_step_model(ksp_, x_, R, nullptr, NV, &step));
    const MeritFunction merit = [&](double w, double *phi) {
      PetscFunctionBeginUser;
      for (std::size_t i = 0; i < q_new.size(); ++i) q_try[i] = q_new[i] + w * dq[i];
      *phi = dual_residual(q_try);
      if (!std::isfinite(*phi)) *phi = INFINITY;
      PetscFunctionReturn(0);
    };
    LineSearchResult ls;
    PetscCall(merit_line_search(LineSearchOptions(), 1.0, r, step.slope, merit, &ls));
    ++newton;
    if (!ls.accepted) { // R holds the last trial's residual: restore it
      r = dual_residual(q_new);
      // a chord step with an old Jacobian: once more with a fresh one
      if (reuse_.lagged_operator && since_pc_ > 1) {
        refresh_next = true;
        continue;
      }
      break;
    }
    q_new.swap(q_try);
    r = ls.phi;
  }
  st->newton = newton;
  st->linear = lin;
  st->r0 = r0;
  st->r = r;
  st->atol = atol;
  PetscFunctionReturn(0);
}

template class DualTimeStepSolver<2>;
template class DualTimeStepSolver<3>;

} // namespace sdeu
