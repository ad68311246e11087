#include "solvers/steady_solver.hpp"

#include <cmath>
#include <cstring>

#include "jacobian/rank_one_operator.hpp"

namespace sdeu {

namespace {

struct Events {
  PetscLogEvent residual, assembly, pc_setup, ksp;
};

PetscErrorCode register_events(Events *e) {
  PetscClassId id;
  PetscFunctionBeginUser;
  PetscCall(PetscClassIdRegister("sdeu steady", &id));
  PetscCall(PetscLogEventRegister("SteadyResidual", id, &e->residual));
  PetscCall(PetscLogEventRegister("SteadyJacAssem", id, &e->assembly));
  PetscCall(PetscLogEventRegister("SteadyPCSetUp", id, &e->pc_setup));
  PetscCall(PetscLogEventRegister("SteadyKSPSolve", id, &e->ksp));
  PetscFunctionReturn(0);
}

template <int D> bool physical(const FlowProblem<D> &p, const std::vector<double> &q) {
  for (std::size_t c = 0; c < p.conn.cells; ++c) {
    const State<double, D> s = load_state<D>(q.data(), int(c));
    if (!(s[kDensity] > 0.0) || !(pressure<D>(s, p.scheme.gas) > 0.0)) return false;
  }
  return true;
}

// Largest ω ≤ 1 with |Δρ|/ρ and |Δp|/p at most `limit` (p linearised).
template <int D> double positivity_relaxation(const FlowProblem<D> &p, const std::vector<double> &q, const double *dq,
                                              double limit) {
  constexpr int NV = D + 2;
  double worst = 0.0;
  const double gm1 = p.scheme.gas.gamma - 1.0;
  for (std::size_t c = 0; c < p.conn.cells; ++c) {
    const double *s = &q[NV * c], *d = dq + NV * c;
    const double rho = s[kDensity];
    double ke = 0.0, dke = 0.0;
    for (int k = 0; k < D; ++k) {
      ke += 0.5 * s[kMomentum + k] * s[kMomentum + k] / rho;
      dke += s[kMomentum + k] / rho * d[kMomentum + k];
    }
    dke -= ke / rho * d[kDensity];
    const double pr = gm1 * (s[NV - 1] - ke), dp = gm1 * (d[NV - 1] - dke);
    worst = std::max({worst, std::abs(d[kDensity]) / rho, std::abs(dp) / pr});
  }
  return worst > limit ? limit / worst : 1.0;
}

} // namespace

template <int D> double residual_norm(const FlowProblem<D> &p, const double *q, std::vector<double> &R, long *bad_cell) {
  R.resize(p.unknowns());
  residual<D>(p.conn, p.scheme, p.geom, q, R.data());
  double s = 0.0;
  *bad_cell = -1;
  for (std::size_t i = 0; i < R.size(); ++i) {
    if (!std::isfinite(R[i]) && *bad_cell < 0) *bad_cell = long(i / (D + 2));
    s += R[i] * R[i];
  }
  return *bad_cell >= 0 ? NAN : std::sqrt(s);
}

template <int D>
PetscErrorCode solve_steady(MPI_Comm comm, const FlowProblem<D> &p, const SteadyOptions &o, std::vector<double> &q,
                            SteadyResult *res, const std::function<PetscErrorCode()> &after_setup) {
  constexpr int NV = D + 2;
  Events ev;
  KSP ksp;
  PC pc;
  Mat A, P = nullptr;
  Vec b, x;
  PetscFunctionBeginUser;
  PetscCall(register_events(&ev));
  const double t_start = MPI_Wtime();
  PetscCall(KSPCreate(comm, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "steady_"));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 60));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCILU));
  // ILU(1) of the first-order Jacobian (the default preconditioning matrix);
  // ILU(1) of the exact second-order Jacobian stalls GMRES at CFL ~300 on
  // fine grids (bench/results/bench.md compares the variants)
  PetscCall(PCFactorSetLevels(pc, 1));
  PetscCall(PCFactorSetMatOrderingType(pc, MATORDERINGNATURAL));
  // Right preconditioning: GMRES then minimises the true linear residual, so
  // the Eisenstat-Walker forcing term bounds ||J dq + R|| / ||R||. With left
  // preconditioning it bounds the ILU-preconditioned residual only, which on
  // fine grids at CFL >~ 100 (ILU of the second-order Jacobian far from
  // diagonal dominance) let "converged" steps have ||J dq + R|| > ||R||.
  PetscCall(KSPSetPCSide(ksp, PC_RIGHT));
  PetscCall(KSPSetFromOptions(ksp));
  PetscBool user_rtol = PETSC_FALSE;
  PetscCall(PetscOptionsHasName(nullptr, "steady_", "-ksp_rtol", &user_rtol));

  PetscCall(create_flow_matrix(comm, p.conn, NV, "steady_", &A));
  if (o.first_order_pc) PetscCall(create_flow_matrix(comm, p.conn, NV, "steady_", &P));
  // with the far-field vortex the exact Jacobian is A + u wᵀ: the Krylov
  // method iterates on that shell, the preconditioner is built from A (or P)
  Mat Op = nullptr;
  if (p.scheme.vortex.on) PetscCall(create_rank_one_operator(A, &Op));
  PetscCall(MatCreateVecs(A, &x, &b));
  if (after_setup) PetscCall(after_setup());
  Scheme<D> first_order = p.scheme;
  first_order.muscl.order = Reconstruction::FirstOrder;

  for (std::size_t c = 0; c < p.conn.cells; ++c) {
    const State<double, D> s0 = load_state<D>(q.data(), int(c));
    const double pr = pressure<D>(s0, p.scheme.gas);
    const CellIndex &ci = p.conn.cell_index[c];
    PetscCheck(s0[kDensity] > 0.0 && pr > 0.0, comm, PETSC_ERR_USER_INPUT,
               "the initial state is not physical in cell %zu (block %d, i %d, j %d, k %d): density %g, pressure %g",
               c, ci.block, ci.i, ci.j, ci.k, s0[kDensity], pr);
  }
  std::vector<double> R, Rtrial, qtrial(q.size());
  std::vector<PetscScalar> diag(p.conn.cells);
  long bad = -1;
  PetscCall(PetscLogEventBegin(ev.residual, 0, 0, 0, 0));
  double t0 = MPI_Wtime();
  res->r0 = res->r = residual_norm<D>(p, q.data(), R, &bad);
  res->t_residual += MPI_Wtime() - t0;
  PetscCall(PetscLogEventEnd(ev.residual, 0, 0, 0, 0));
  PetscCheck(bad < 0, comm, PETSC_ERR_FP, "the initial state gives a non-finite residual in cell %ld", bad);
  // round-off floor: 2 ulps of the flux terms that cancel in R
  res->round_off_floor = 2.0 * 2.2e-16 * flux_magnitude_norm<D>(p, p.geom, q.data());
  {
    const char *kt, *pt;
    PetscCall(KSPGetType(ksp, &kt));
    PetscCall(PCGetType(pc, &pt));
    res->ksp_type = kt;
    res->pc_type = pt ? pt : "";
    MatType mt;
    PetscCall(MatGetType(A, &mt));
    res->mat_type = mt;
  }
  if (!o.quiet)
    PetscCall(PetscPrintf(comm, "  %4s %12s %10s %8s %9s %6s %6s %8s\n", "it", "|R|", "|R|/|R0|", "rate", "CFL", "lin",
                          "relax", "sec"));
  if (!o.quiet)
    PetscCall(PetscPrintf(comm, "  %4d %12.4e %10.3e %8s %9s %6s %6s %8.3f\n", 0, res->r, 1.0, "-", "-", "-", "-",
                          MPI_Wtime() - t_start));
  double r_prev = res->r, cfl = o.cfl_initial;
  int rejected = 0;
  for (int it = 1;; ++it) {
    if (res->r <= o.rtol * res->r0 || res->r <= o.atol || res->r <= res->round_off_floor) {
      res->converged = true;
      res->reason = res->r <= o.rtol * res->r0 ? "relative tolerance"
                    : res->r <= o.atol         ? "absolute tolerance"
                                               : "round-off floor reached";
      break;
    }
    if (it > o.max_it) {
      res->reason = "maximum number of iterations reached";
      break;
    }
    const std::vector<double> rad = spectral_radius<D>(p, q.data());
    for (std::size_t c = 0; c < p.conn.cells; ++c) diag[c] = rad[c] / cfl;

    PetscCall(PetscLogEventBegin(ev.assembly, 0, 0, 0, 0));
    t0 = MPI_Wtime();
    PetscCall(assemble_flow_jacobian<D>(p.conn, p.scheme, p.geom, q.data(), diag.data(), A));
    if (P) PetscCall(assemble_flow_jacobian<D>(p.conn, first_order, p.geom, q.data(), diag.data(), P));
    res->t_assembly += MPI_Wtime() - t0;
    PetscCall(PetscLogEventEnd(ev.assembly, 0, 0, 0, 0));
    if (Op) PetscCall(set_rank_one(Op, vortex_coupling<D>(p.conn, p.scheme, p.geom, q.data())));
    PetscCall(KSPSetOperators(ksp, Op ? Op : A, P ? P : A));

    // inexact Newton: Eisenstat–Walker forcing η = 0.9 (‖R_n‖/‖R_{n−1}‖)², in [1e-12, 1e-2]
    if (!user_rtol) {
      const double ratio = it == 1 ? 1.0 : res->r / r_prev;
      PetscCall(KSPSetTolerances(ksp, std::min(1e-2, std::max(1e-12, 0.9 * ratio * ratio)), 1e-300, PETSC_DEFAULT,
                                 PETSC_DEFAULT));
    }
    PetscScalar *bb;
    PetscCall(VecGetArray(b, &bb));
    for (std::size_t i = 0; i < R.size(); ++i) bb[i] = -R[i];
    PetscCall(VecRestoreArray(b, &bb));

    PetscCall(PetscLogEventBegin(ev.pc_setup, 0, 0, 0, 0));
    t0 = MPI_Wtime();
    PetscCall(KSPSetUp(ksp));
    PetscCall(PCSetUp(pc));
    res->t_pc_setup += MPI_Wtime() - t0;
    PetscCall(PetscLogEventEnd(ev.pc_setup, 0, 0, 0, 0));
    PetscCall(PetscLogEventBegin(ev.ksp, 0, 0, 0, 0));
    t0 = MPI_Wtime();
    PetscCall(KSPSolve(ksp, b, x));
    res->t_ksp += MPI_Wtime() - t0;
    PetscCall(PetscLogEventEnd(ev.ksp, 0, 0, 0, 0));
    PetscInt lits;
    KSPConvergedReason kr;
    PetscCall(KSPGetIterationNumber(ksp, &lits));
    PetscCall(KSPGetConvergedReason(ksp, &kr));
    res->linear_iterations += int(lits);

    const PetscScalar *xx;
    PetscCall(VecGetArrayRead(x, &xx));
    std::vector<double> dq(q.size());
    bool finite = true;
    for (std::size_t i = 0; i < dq.size(); ++i) {
      dq[i] = PetscRealPart(xx[i]);
      finite = finite && std::isfinite(dq[i]);
    }
    PetscCall(VecRestoreArrayRead(x, &xx));

    // Trial steps: ω keeps ρ and p positive (≤ 50 % change; 20 % held the CFL
    // for tens of steps while a shock moved), then is halved
    // while the trial state is unphysical (a domain error) or its residual
    // grows by more than 1.5×; a step that fails six cuts is rejected and
    // the CFL cut to a quarter.
    double omega = finite ? positivity_relaxation<D>(p, q, dq.data(), 0.5) : 0.0;
    double r_trial = NAN;
    bool accepted = false;
    for (int cut = 0; finite && cut < 6; ++cut, omega *= 0.5) {
      for (std::size_t i = 0; i < q.size(); ++i) qtrial[i] = q[i] + omega * dq[i];
      if (!physical<D>(p, qtrial)) continue;
      PetscCall(PetscLogEventBegin(ev.residual, 0, 0, 0, 0));
      t0 = MPI_Wtime();
      r_trial = residual_norm<D>(p, qtrial.data(), Rtrial, &bad);
      res->t_residual += MPI_Wtime() - t0;
      PetscCall(PetscLogEventEnd(ev.residual, 0, 0, 0, 0));
      if (std::isfinite(r_trial) && r_trial <= 1.5 * res->r) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      PetscCheck(++rejected <= 30 && cfl > 1e-3, comm, PETSC_ERR_NOT_CONVERGED,
                 "steady solve: no acceptable update at iteration %d even at CFL %g (linear solver: %s)", it, cfl,
                 KSPConvergedReasons[kr]);
      cfl *= 0.25;
      --it;
      continue;
    }
    const double cfl_used = cfl;
    // switched evolution relaxation (Mulder & van Leer 1985): CFL_0 (‖R_0‖/‖R_n‖)^p,
    // never below what earlier steps reached, at most ×10 per step; a step
    // limited by the guards holds it, a strongly limited one halves it.
    if (omega >= 1.0)
      cfl = std::min(o.cfl_max, std::max(cfl, std::min(10.0 * cfl, o.cfl_initial * std::pow(res->r0 / r_trial, o.cfl_exponent))));
    else if (omega < 0.1)
      cfl = std::max(0.1 * o.cfl_initial, 0.5 * cfl);
    q.swap(qtrial);
    R.swap(Rtrial);
    r_prev = res->r;
    res->r = r_trial;
    res->iterations = it;
    res->history.push_back({it, res->r, cfl_used, omega, MPI_Wtime() - t_start, int(lits)});
    if (!o.quiet)
      PetscCall(PetscPrintf(comm, "  %4d %12.4e %10.3e %8.2e %9.2e %6d %6.3f %8.3f\n", it, res->r, res->r / res->r0,
                            res->r / r_prev, cfl_used,
                            int(lits), omega, MPI_Wtime() - t_start));
  }
  res->wall_seconds = MPI_Wtime() - t_start;
  {
    double worst = -1.0;
    for (std::size_t c = 0; c < p.conn.cells; ++c) {
      double s2 = 0.0;
      for (int m = 0; m < NV; ++m) s2 += R[NV * c + m] * R[NV * c + m];
      if (s2 > worst) worst = s2, res->worst_cell = long(c);
    }
  }
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&b));
  PetscCall(MatDestroy(&Op));
  PetscCall(MatDestroy(&A));
  PetscCall(MatDestroy(&P));
  PetscCall(KSPDestroy(&ksp));
  PetscFunctionReturn(0);
}

template PetscErrorCode solve_steady<2>(MPI_Comm, const FlowProblem<2> &, const SteadyOptions &, std::vector<double> &,
                                        SteadyResult *, const std::function<PetscErrorCode()> &);
template PetscErrorCode solve_steady<3>(MPI_Comm, const FlowProblem<3> &, const SteadyOptions &, std::vector<double> &,
                                        SteadyResult *, const std::function<PetscErrorCode()> &);
template double residual_norm<2>(const FlowProblem<2> &, const double *, std::vector<double> &, long *);
template double residual_norm<3>(const FlowProblem<3> &, const double *, std::vector<double> &, long *);

} // namespace sdeu
