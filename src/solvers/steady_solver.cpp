#include "solvers/steady_solver.hpp"

#include "solvers/grid_sequencing.hpp"
#include "solvers/newton_globalization.hpp"

#include <cmath>
#include <cstring>

#include "jacobian/rank_one_operator.hpp"
#include "parallel/block_jacobi_defaults.hpp"
#include "parallel/distributed_problem.hpp"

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

// the first cell (global id) with a non-positive density or pressure, −1 if none
template <int D> long first_unphysical_cell(const FlowProblem<D> &p, const std::vector<double> &q) {
  long bad = -1;
  for (std::size_t c = 0; c < p.owned() && bad < 0; ++c) {
    const State<double, D> s = load_state<D>(q.data(), int(c));
    if (!(s[kDensity] > 0.0) || !(pressure<D>(s, p.scheme.gas) > 0.0)) bad = global_cell<D>(p, long(c));
  }
  if (!p.halo) return bad;
  const long first = p.halo->min(bad < 0 ? LONG_MAX : bad);
  return first == LONG_MAX ? -1 : first;
}

template <int D> bool physical(const FlowProblem<D> &p, const std::vector<double> &q) {
  return first_unphysical_cell<D>(p, q) < 0;
}

// Largest ω ≤ 1 with |Δρ|/ρ and |Δp|/p at most `limit` (p linearised);
// `worst`, if given, gets the cell that sets it.
template <int D> double positivity_relaxation(const FlowProblem<D> &p, const std::vector<double> &q, const double *dq,
                                              double limit, long *worst_cell = nullptr) {
  constexpr int NV = D + 2;
  double worst = 0.0;
  const double gm1 = p.scheme.gas.gamma - 1.0;
  for (std::size_t c = 0; c < p.owned(); ++c) {
    const double *s = &q[NV * c], *d = dq + NV * c;
    const double rho = s[kDensity];
    double ke = 0.0, dke = 0.0;
    for (int k = 0; k < D; ++k) {
      ke += 0.5 * s[kMomentum + k] * s[kMomentum + k] / rho;
      dke += s[kMomentum + k] / rho * d[kMomentum + k];
    }
    dke -= ke / rho * d[kDensity];
    const double pr = gm1 * (s[NV - 1] - ke), dp = gm1 * (d[NV - 1] - dke);
    const double change = std::max(std::abs(d[kDensity]) / rho, std::abs(dp) / pr);
    if (change > worst) {
      worst = change;
      if (worst_cell) *worst_cell = long(c);
    }
  }
  worst = max_over_ranks<D>(p, worst);
  return worst > limit ? limit / worst : 1.0;
}

// Van Albada weight w_a = (b² + ε)/(a² + b² + 2ε) of the density slope on
// both sides of every interior face (muscl.hpp), −1 where there is none: a
// change by more than ½ between steps is a limiter switch.
template <int D> std::vector<float> limiter_weights(const FlowProblem<D> &p, const double *q) {
  constexpr int NV = D + 2;
  std::vector<float> w(2 * p.conn.faces.size(), -1.0f);
  for (std::size_t fi = 0; fi < p.conn.faces.size(); ++fi) {
    const Face &f = p.conn.faces[fi];
    if (f.cell[2] == kNoCell) continue;
    const double eps = p.scheme.limiter_eps[fi][kDensity];
    const double rL = q[NV * f.cell[1]], rR = q[NV * f.cell[2]];
    if (f.cell[0] != kNoCell) {
      const double a = rR - rL, b = rL - q[NV * f.cell[0]];
      w[2 * fi] = float((b * b + eps) / (a * a + b * b + 2 * eps));
    }
    if (f.cell[3] != kNoCell) {
      const double a = rL - rR, b = rR - q[NV * f.cell[3]];
      w[2 * fi + 1] = float((b * b + eps) / (a * a + b * b + 2 * eps));
    }
  }
  return w;
}

// -steady_monitor_detail: what limited the step (the guard, the line search),
// what the linear solve reached against its forcing term, what the
// linearisation predicted against the first trial, and how many limiter
// weights switched (with the share of ‖R‖² in the cells next to them).
template <int D>
PetscErrorCode print_step_detail(MPI_Comm comm, const FlowProblem<D> &p, const LinearStep &lin, double omega_guard,
                                 long guard_cell, double phi_first, const LineSearchResult &ls, StepLimit limit,
                                 const std::vector<double> &q, const std::vector<double> &R, std::vector<float> *w_prev) {
  constexpr int NV = D + 2;
  PetscFunctionBeginUser;
  std::vector<float> w = limiter_weights<D>(p, q.data());
  std::vector<char> near(p.conn.cells, 0);
  int switches = 0;
  if (!w_prev->empty())
    for (std::size_t k = 0; k < w.size(); ++k)
      if (w[k] >= 0.0f && std::abs(w[k] - (*w_prev)[k]) > 0.5f) {
        ++switches;
        const Face &f = p.conn.faces[k / 2];
        near[f.cell[1]] = near[f.cell[2]] = 1;
      }
  double r_all = 0.0, r_near = 0.0;
  for (std::size_t c = 0; c < p.owned(); ++c)
    for (int m = 0; m < NV; ++m) {
      r_all += R[NV * c + m] * R[NV * c + m];
      if (near[c]) r_near += R[NV * c + m] * R[NV * c + m];
    }
  // (on more than one rank the sums are global, the switches and the guard cell this rank's)
  r_all = sum_over_ranks<D>(p, r_all);
  r_near = sum_over_ranks<D>(p, r_near);
  w_prev->swap(w);
  const CellIndex gi = guard_cell >= 0 ? p.conn.cell_index[guard_cell] : CellIndex{};
  PetscCall(PetscPrintf(comm,
                        "        ksp %s, eta %.1e: |A dq + R|/|R| %.2e; |R + J dq|/|R| %.2e, first trial %.2e; "
                        "guard %.3f (cell i %d j %d), %d cuts: %s; %d limiter switches (%.0f %% of |R|^2)\n",
                        KSPConvergedReasons[lin.reason], lin.eta, lin.achieved, lin.newton_model, phi_first,
                        omega_guard, gi.i, gi.j, ls.cuts, step_limit_name(limit), switches, r_all > 0 ? 100.0 * r_near / r_all : 0.0));
  PetscFunctionReturn(0);
}

// The problem with the van Albada ε of every face times s³ (K → sK in
// muscl.hpp): a smoother limiter, for the continuation stage.
template <int D> FlowProblem<D> smoothed_limiter_problem(const FlowProblem<D> &p, double s) {
  FlowProblem<D> sp = p;
  for (auto &eps : sp.scheme.limiter_eps)
    for (int m = 0; m < D + 2; ++m) eps[m] *= s * s * s;
  return sp;
}

} // namespace

// On a rank's part, over its owned cells and summed over the ranks; the
// ghost rows of R (partial sums) are zeroed, and bad_cell is a global id.
template <int D> double residual_norm(const FlowProblem<D> &p, const double *q, std::vector<double> &R, long *bad_cell) {
  R.resize(p.unknowns());
  residual<D>(p.conn, p.scheme, p.geom, q, R.data());
  std::fill(R.begin() + long(p.owned() * (D + 2)), R.end(), 0.0);
  double s = 0.0;
  *bad_cell = -1;
  for (std::size_t i = 0; i < R.size(); ++i) {
    if (!std::isfinite(R[i]) && *bad_cell < 0) *bad_cell = long(i / (D + 2));
    s += R[i] * R[i];
  }
  if (p.halo) {
    const long first = p.halo->min(*bad_cell < 0 ? LONG_MAX : global_cell<D>(p, *bad_cell));
    *bad_cell = first == LONG_MAX ? -1 : first;
    s = p.halo->sum(s);
  }
  return *bad_cell >= 0 ? NAN : std::sqrt(s);
}

namespace {

// The Newton–PTC iteration on the problem p: the whole one, or this rank's
// part of it (q then holds the local cells, ghosts included). r_given: ‖R‖
// of the state the caller gave (the reference of -steady_rtol and of the CFL law).
template <int D>
PetscErrorCode newton_ptc(MPI_Comm comm, const FlowProblem<D> &p, const SteadyOptions &o, std::vector<double> &q,
                          SteadyResult *res, const std::function<PetscErrorCode()> &after_setup, double r_given,
                          double t_start) {
  constexpr int NV = D + 2;
  Events ev;
  KSP ksp;
  PC pc;
  Mat A, P = nullptr;
  Vec b, x;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCall(register_events(&ev));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  std::vector<double> R, Rtrial, qtrial(q.size());
  long bad = -1;
  PetscCall(KSPCreate(comm, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "steady_"));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 60));
  PetscCall(KSPGetPC(ksp, &pc));
  // ILU(1) of the first-order Jacobian (the default preconditioning matrix);
  // ILU(1) of the exact second-order Jacobian stalls GMRES at CFL ~300 on
  // fine grids (bench/results/bench.md compares the variants). On more than
  // one rank block Jacobi with that ILU(1) on each rank's block
  // (block_jacobi_defaults.hpp); -steady_pc_type asm, -steady_sub_pc_type ... choose others.
  if (size > 1) PetscCall(PCSetType(pc, PCBJACOBI));
  else {
    PetscCall(PCSetType(pc, PCILU));
    PetscCall(PCFactorSetLevels(pc, 1));
    PetscCall(PCFactorSetMatOrderingType(pc, MATORDERINGNATURAL));
  }
  // Right preconditioning: GMRES then minimises the true linear residual, so
  // the Eisenstat-Walker forcing term bounds ||J dq + R|| / ||R||. With left
  // preconditioning it bounds the ILU-preconditioned residual only, which on
  // fine grids at CFL >~ 100 (ILU of the second-order Jacobian far from
  // diagonal dominance) let "converged" steps have ||J dq + R|| > ||R||.
  PetscCall(KSPSetPCSide(ksp, PC_RIGHT));
  PetscCall(KSPSetFromOptions(ksp));
  PetscBool user_rtol = PETSC_FALSE;
  PetscCall(PetscOptionsHasName(nullptr, "steady_", "-ksp_rtol", &user_rtol));

  const LocalNumbering *numbering = p.halo ? &p.halo->numbering() : nullptr;
  PetscCall(create_flow_matrix(comm, p.conn, NV, "steady_", &A, nullptr, numbering));
  if (o.first_order_pc) PetscCall(create_flow_matrix(comm, p.conn, NV, "steady_", &P, nullptr, numbering));
  // with the far-field vortex the exact Jacobian is A + u wᵀ: the Krylov
  // method iterates on that shell, the preconditioner is built from A (or P)
  Mat Op = nullptr;
  if (p.scheme.vortex.on) PetscCall(create_rank_one_operator(A, &Op));
  PetscCall(MatCreateVecs(A, &x, &b));
  if (after_setup) PetscCall(after_setup());
  Scheme<D> first_order = p.scheme;
  first_order.muscl.order = Reconstruction::FirstOrder;

  const long bad0 = first_unphysical_cell<D>(p, q);
  if (bad0 >= 0 && !p.halo) {
    const State<double, D> s0 = load_state<D>(q.data(), int(bad0));
    const CellIndex &ci = p.conn.cell_index[bad0];
    SETERRQ(comm, PETSC_ERR_USER_INPUT,
            "the initial state is not physical in cell %ld (block %d, i %d, j %d, k %d): density %g, pressure %g", bad0,
            ci.block, ci.i, ci.j, ci.k, s0[kDensity], pressure<D>(s0, p.scheme.gas));
  }
  PetscCheck(bad0 < 0, comm, PETSC_ERR_USER_INPUT, "the initial state is not physical in cell %ld", bad0);
  std::vector<PetscScalar> diag(p.conn.cells);
  PetscCall(PetscLogEventBegin(ev.residual, 0, 0, 0, 0));
  double t0 = MPI_Wtime();
  res->r = residual_norm<D>(p, q.data(), R, &bad);
  res->r0 = std::isfinite(r_given) ? std::max(r_given, res->r) : res->r;
  res->t_residual += MPI_Wtime() - t0;
  PetscCall(PetscLogEventEnd(ev.residual, 0, 0, 0, 0));
  PetscCheck(bad < 0, comm, PETSC_ERR_FP, "the initial state gives a non-finite residual in cell %ld", bad);
  // round-off floor: 2 ulps of the flux terms that cancel in R
  res->round_off_floor = 2.0 * 2.2e-16 * std::sqrt(sum_over_ranks<D>(p, flux_magnitude_squared<D>(p, p.geom, q.data())));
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
    PetscCall(PetscPrintf(comm, "  %4d %12.4e %10.3e %8s %9s %6s %6s %8.3f\n", 0, res->r, res->r / res->r0, "-", "-", "-", "-",
                          MPI_Wtime() - t_start));
  double r_prev = res->r;
  CflLaw cfl(o.cfl, res->r0);
  std::vector<double> dq(q.size());
  std::vector<float> w_prev; // limiter weights of the last state (-steady_monitor_detail)
  int rejected = 0;
  // Limiter continuation: after `smoothing_trigger` steps the line search
  // cut, the solve goes on with the smoother limiter of smoothed_limiter_problem
  // (measured on the NACA 0012, Mach 0.8, α 4°: the trial residuals of the cut
  // steps were 1.2–3.3 ‖R‖ with the guard inactive; K 5 instead of 1 converges
  // in 35 steps where K 1 stalls, and from its solution K 1 takes 9 Newton
  // steps). Once that problem is solved to smoothing_rtol the exact one is
  // restored, so the converged state solves the exact discrete equations.
  FlowProblem<D> smooth;
  const FlowProblem<D> *cur = &p; // the problem being solved: p, or smooth for a while
  int cut_steps = 0, stage_start = 0;
  bool smoothed = false;
  auto switch_problem = [&](const FlowProblem<D> *to, int it, const char *what) {
    PetscFunctionBeginUser;
    cur = to;
    res->r = residual_norm<D>(*cur, q.data(), R, &bad);
    stage_start = it - 1;
    cfl = CflLaw(o.cfl, res->r0);
    if (!o.quiet) PetscCall(PetscPrintf(comm, "  limiter continuation: %s, |R|/|R0| %.3e\n", what, res->r / res->r0));
    PetscFunctionReturn(0);
  };
  for (int it = 1;; ++it) {
    if (cur != &p && res->r <= o.smoothing_rtol * res->r0) PetscCall(switch_problem(&p, it, "released"));
    if (cur == &p && !smoothed && o.smoothing > 1.0 && cut_steps >= o.smoothing_trigger) {
      smoothed = true;
      smooth = smoothed_limiter_problem<D>(p, o.smoothing);
      char what[80];
      std::snprintf(what, sizeof what, "limiter epsilon x %g after %d cut steps", std::pow(o.smoothing, 3), cut_steps);
      PetscCall(switch_problem(&smooth, it, what));
    }
    if (cur == &p && (res->r <= o.rtol * res->r0 || res->r <= o.atol || res->r <= res->round_off_floor)) {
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
    // A stall: ‖R‖ has not fallen below half its best of `stall_window`
    // steps ago. Newton–PTC then wanders at a CFL the linearisation cannot
    // follow; a flow without a steady state (shock buffet, shedding) looks
    // the same, so the message says both.
    if (o.stall_window > 0 && it >= stage_start + o.stall_window + 2 &&
        res->history[it - 2 - o.stall_window].best_residual <= 2.0 * res->history[it - 2].best_residual) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "stalled: |R| has not halved over the last %d steps (best |R|/|R0| %.2e); the flow may have no "
                    "steady state here (try sdeu unsteady), or needs more pseudo time (-steady_max_it)",
                    o.stall_window, res->history[it - 2].best_residual / res->r0);
      res->reason = why;
      break;
    }
    const std::vector<double> rad = spectral_radius<D>(p, q.data());
    for (std::size_t c = 0; c < p.conn.cells; ++c) diag[c] = rad[c] / cfl.cfl();

    PetscCall(PetscLogEventBegin(ev.assembly, 0, 0, 0, 0));
    t0 = MPI_Wtime();
    if (P && o.face_state_pc)
      PetscCall(assemble_flow_jacobian_and_face_state_pc<D>(p.conn, cur->scheme, p.geom, q.data(), diag.data(), A, P));
    else {
      PetscCall(assemble_flow_jacobian<D>(p.conn, cur->scheme, p.geom, q.data(), diag.data(), A));
      if (P) PetscCall(assemble_flow_jacobian<D>(p.conn, first_order, p.geom, q.data(), diag.data(), P));
    }
    res->t_assembly += MPI_Wtime() - t0;
    PetscCall(PetscLogEventEnd(ev.assembly, 0, 0, 0, 0));
    if (Op) {
      RankOneTerm t = vortex_coupling<D>(p.conn, p.scheme, p.geom, q.data());
      PetscCall(owned_rank_one<D>(p, &t));
      PetscCall(set_rank_one(Op, t));
    }
    PetscCall(KSPSetOperators(ksp, Op ? Op : A, P ? P : A));

    // inexact Newton: Eisenstat–Walker forcing η = 0.9 (‖R_n‖/‖R_{n−1}‖)², in [1e-12, 1e-2],
    // and never below what the round-off floor needs (½ floor/‖R‖: a
    // tighter solve buys digits R cannot show; on 720 × 120 the last step
    // took 425 GMRES iterations at η 1e-12)
    if (!user_rtol) {
      const double ratio = it == 1 ? 1.0 : res->r / r_prev;
      const double eta = std::max({1e-12, 0.9 * ratio * ratio, 0.5 * res->round_off_floor / res->r});
      PetscCall(KSPSetTolerances(ksp, std::min(1e-2, eta), 1e-300, PETSC_DEFAULT, PETSC_DEFAULT));
    }
    PetscScalar *bb;
    PetscInt n_own;
    PetscCall(VecGetLocalSize(b, &n_own));
    PetscCall(VecGetArray(b, &bb));
    for (PetscInt i = 0; i < n_own; ++i) bb[i] = -R[i];
    PetscCall(VecRestoreArray(b, &bb));

    PetscCall(PetscLogEventBegin(ev.pc_setup, 0, 0, 0, 0));
    t0 = MPI_Wtime();
    PetscCall(KSPSetUp(ksp));
    PetscCall(PCSetUp(pc));
    if (size > 1 && it == 1) PetscCall(block_jacobi_sub_defaults(pc, "steady_"));
    res->t_pc_setup += MPI_Wtime() - t0;
    PetscCall(PetscLogEventEnd(ev.pc_setup, 0, 0, 0, 0));
    PetscCall(PetscLogEventBegin(ev.ksp, 0, 0, 0, 0));
    t0 = MPI_Wtime();
    PetscCall(KSPSolve(ksp, b, x));
    res->t_ksp += MPI_Wtime() - t0;
    PetscCall(PetscLogEventEnd(ev.ksp, 0, 0, 0, 0));
    PetscInt lits;
    PetscCall(KSPGetIterationNumber(ksp, &lits));
    res->linear_iterations += int(lits);

    const PetscScalar *xx;
    PetscCall(VecGetArrayRead(x, &xx));
    bool finite = true;
    for (PetscInt i = 0; i < n_own; ++i) {
      dq[i] = PetscRealPart(xx[i]);
      finite = finite && std::isfinite(dq[i]);
    }
    PetscCall(VecRestoreArrayRead(x, &xx));
    if (p.halo) PetscCall(p.halo->exchange(dq.data())); // q + ω Δq stays consistent on the ghosts
    finite = all_ranks<D>(p, finite);

    // The line search on the pseudo-time step's residual (newton_globalization.hpp):
    // from the positivity guard's ω (≤ 50 % change of ρ and p; 20 % held the
    // CFL for tens of steps while a shock moved), backtracking on
    // φ(ω) = ‖R(q + ωΔq) + ω DΔq‖ with slope 2 Rᵀ(D + J)Δq from the KSP's operator.
    LinearStep lin;
    PetscCall(linear_step_model(ksp, x, R, diag.data(), NV, &lin));
    long guard_cell = -1;
    const double omega_guard = finite ? positivity_relaxation<D>(p, q, dq.data(), 0.5, &guard_cell) : 0.0;
    double r_trial = NAN, phi_first = NAN;
    const MeritFunction merit = [&](double omega, double *phi) {
      PetscFunctionBeginUser;
      for (std::size_t i = 0; i < q.size(); ++i) qtrial[i] = q[i] + omega * dq[i];
      *phi = INFINITY;
      if (physical<D>(p, qtrial)) {
        PetscCall(PetscLogEventBegin(ev.residual, 0, 0, 0, 0));
        t0 = MPI_Wtime();
        r_trial = residual_norm<D>(*cur, qtrial.data(), Rtrial, &bad);
        res->t_residual += MPI_Wtime() - t0;
        PetscCall(PetscLogEventEnd(ev.residual, 0, 0, 0, 0));
        if (std::isfinite(r_trial))
          *phi = o.steady_merit ? r_trial : pseudo_time_merit(Rtrial, omega, lin.Ddq, p.halo ? comm : MPI_COMM_SELF);
      }
      if (std::isnan(phi_first)) phi_first = *phi / res->r;
      PetscFunctionReturn(0);
    };
    LineSearchResult ls;
    PetscCall(merit_line_search(o.line_search, omega_guard, res->r, lin.slope, merit, &ls));
    const StepLimit limit = !ls.accepted     ? StepLimit::Rejected
                            : ls.cuts > 0    ? StepLimit::LineSearch
                            : ls.omega < 1.0 ? StepLimit::Positivity
                                             : StepLimit::Full;
    if (o.monitor_detail) PetscCall(print_step_detail<D>(comm, p, lin, omega_guard, guard_cell, phi_first, ls, limit,
                                                          ls.accepted ? qtrial : q, ls.accepted ? Rtrial : R, &w_prev));
    const double cfl_used = cfl.cfl();
    if (!ls.accepted) {
      if (++rejected > 30 || cfl_used < 1e-3) {
        char why[160];
        std::snprintf(why, sizeof why, "no acceptable update at iteration %d even at CFL %g (linear solver: %s)", it,
                      cfl_used, KSPConvergedReasons[lin.reason]);
        res->reason = why;
        break;
      }
      cfl.rejected(res->r);
      --it;
      continue;
    }
    cfl.accepted(limit, ls.omega, r_trial);
    if (limit == StepLimit::LineSearch) ++cut_steps;
    if (cur != &p) ++res->smoothed_steps;
    q.swap(qtrial);
    R.swap(Rtrial);
    r_prev = res->r;
    res->r = r_trial;
    res->iterations = it;
    res->history.push_back({it, res->r, cfl_used, ls.omega, MPI_Wtime() - t_start, int(lits),
                            std::min(res->r, res->history.empty() ? res->r : res->history.back().best_residual)});
    if (!o.quiet)
      PetscCall(PetscPrintf(comm, "  %4d %12.4e %10.3e %8.2e %9.2e %6d %6.3f %8.3f\n", it, res->r, res->r / res->r0,
                            res->r / r_prev, cfl_used, int(lits), ls.omega, MPI_Wtime() - t_start));
  }
  res->wall_seconds = MPI_Wtime() - t_start;
  {
    double worst = -1.0;
    for (std::size_t c = 0; c < p.owned(); ++c) {
      double s2 = 0.0;
      for (int m = 0; m < NV; ++m) s2 += R[NV * c + m] * R[NV * c + m];
      if (s2 > worst) worst = s2, res->worst_cell = long(c);
    }
    if (p.halo) { // the global id of the worst cell over the ranks
      struct { double v; int i; } mine{worst, int(global_cell<D>(p, res->worst_cell))}, all{};
      PetscCallMPI(MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm));
      res->worst_cell = all.i;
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

} // namespace

// On more than one rank: the Newton iteration runs on this rank's part of p
// (parallel/distributed_problem.hpp) and q, given and returned in the global
// numbering on every rank, is scattered to it and gathered back. The grid
// sequencing works on the global problems (each coarse solve distributes its own).
template <int D>
PetscErrorCode solve_steady(MPI_Comm comm, const FlowProblem<D> &p, const SteadyOptions &o, std::vector<double> &q,
                            SteadyResult *res, const std::function<PetscErrorCode()> &after_setup) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  const double t_start = MPI_Wtime();
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const bool distributed = size > 1 && !p.halo;
  FlowProblem<D> part;
  if (distributed) PetscCall(distribute_problem<D>(comm, p, &part));
  const FlowProblem<D> &pp = distributed ? part : p;
  res->ranks = int(size);
  res->max_owned_cells = std::size_t(max_over_ranks<D>(pp, double(pp.owned())));
  res->max_ghost_cells = std::size_t(max_over_ranks<D>(pp, double(pp.ghost_cells)));
  std::vector<double> q_part = distributed ? part.halo->local_part(q) : std::vector<double>();
  std::vector<double> &qq = distributed ? q_part : q;
  std::vector<double> R;
  long bad = -1;
  // ‖R‖ of the state given (the free stream, usually): the reference of -steady_rtol and of the CFL law
  const double r_given = residual_norm<D>(pp, qq.data(), R, &bad);
  const bool coarsened = o.sequence_levels > 0 && coarsenable(p.grid, o.sequence_min_cells);
  // -steady_freestream_cfl_initial: the initial CFL of the grid started from
  // the free stream (the coarsest of the sequencing), not of the grids after it
  SteadyOptions on = o;
  if (!coarsened && o.from_freestream && o.freestream_cfl_initial > 0) on.cfl.initial = o.freestream_cfl_initial;
  if (coarsened) {
    const FlowProblem<D> pc = coarse_problem<D>(p);
    std::vector<double> qc = uniform_state<D>(pc.conn, pc.scheme.q_inf);
    SteadyOptions oc = o;
    oc.sequence_levels = o.sequence_levels - 1;
    oc.rtol = o.sequence_rtol;
    oc.max_it = o.sequence_max_it;
    oc.from_freestream = true;
    SteadyResult rc;
    if (!o.quiet) PetscCall(PetscPrintf(comm, "  grid sequencing: coarse grid of %zu cells\n", pc.conn.cells));
    PetscCall(solve_steady<D>(comm, pc, oc, qc, &rc));
    // a coarse solve that did not converge still places the shocks better than the free stream
    res->coarse = rc.coarse;
    res->coarse.push_back({pc.conn.cells, rc.iterations, rc.linear_iterations, rc.r / rc.r0, rc.wall_seconds, rc.converged});
    q = inject_state<D>(p, pc, qc);
    if (distributed) q_part = part.halo->local_part(q);
    if (!o.quiet) PetscCall(PetscPrintf(comm, "  grid sequencing: fine grid of %zu cells\n", p.conn.cells));
  }
  PetscCall(newton_ptc<D>(comm, pp, on, qq, res, after_setup, r_given, t_start));
  if (distributed) PetscCall(part.halo->gather_all(q_part.data(), &q));
  PetscFunctionReturn(0);
}

template PetscErrorCode solve_steady<2>(MPI_Comm, const FlowProblem<2> &, const SteadyOptions &, std::vector<double> &,
                                        SteadyResult *, const std::function<PetscErrorCode()> &);
template PetscErrorCode solve_steady<3>(MPI_Comm, const FlowProblem<3> &, const SteadyOptions &, std::vector<double> &,
                                        SteadyResult *, const std::function<PetscErrorCode()> &);
template double residual_norm<2>(const FlowProblem<2> &, const double *, std::vector<double> &, long *);
template double residual_norm<3>(const FlowProblem<3> &, const double *, std::vector<double> &, long *);

} // namespace sdeu
