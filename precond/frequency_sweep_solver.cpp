#include "precond/frequency_sweep_solver.hpp"

#include "jacobian/jacobian_assembly.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace sdeu {

namespace {
// A no-op monitor. PETSc's Richardson takes a shortcut when no monitor is
// set and the PC can apply Richardson itself (PCSOR): it then iterates on the
// preconditioning matrix P instead of the operator A, converging to P⁻¹b.
// The pseudo-time marching needs the true iteration on A with P as the
// (implicit pseudo-time) preconditioner, so a monitor keeps the general path.
PetscErrorCode keep_general_richardson(KSP, PetscInt, PetscReal, void *) { return 0; }
} // namespace

ReusePolicy parse_reuse_policy(const std::string &s) {
  if (s == "none") return ReusePolicy::None;
  if (s == "frequency") return ReusePolicy::Frequency;
  if (s == "sweep") return ReusePolicy::Sweep;
  throw std::runtime_error("unknown reuse policy '" + s + "' (none, frequency, sweep)");
}

const char *reuse_policy_name(ReusePolicy p) {
  switch (p) {
  case ReusePolicy::None: return "none";
  case ReusePolicy::Frequency: return "frequency";
  case ReusePolicy::Sweep: return "sweep";
  }
  return "?";
}

FrequencySweepSolver::~FrequencySweepSolver() {
  KSPDestroy(&ksp_);
  KSPDestroy(&stacked_ksp_);
  MatDestroy(&stacked_op_);
  VecDestroy(&stacked_b_);
  VecDestroy(&stacked_x_);
  MatDestroy(&pc_mat_);
  VecDestroy(&iV_);
  VecDestroy(&r_);
}

namespace {
PetscErrorCode bilu_setup(PC pc) {
  FrequencySweepSolver *s;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &s));
  PetscCall(s->factor_block_ilu());
  PetscFunctionReturn(0);
}

PetscErrorCode bilu_apply(PC pc, Vec x, Vec y) {
  FrequencySweepSolver *s;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &s));
  PetscCall(s->apply_block_ilu(x, y));
  PetscFunctionReturn(0);
}

// A KSP with sdeu's frequency-domain defaults, before the options: prefix
// -lfd_, FGMRES(100), right preconditioning (the Krylov residual is then the
// true residual), the solve tolerance. Flexible GMRES because the default
// preconditioner, the block ILU with single-precision factors, is applied in
// float arithmetic: its rounding makes it a (slightly) different operator at
// every application, which a flexible method absorbs (it keeps the
// preconditioned vectors), while GMRES or BiCGStab stall near 1e-6 (measured:
// the true residual stops at 6e-6 with gmres or bcgs at -lfd_rtol 1e-11).
PetscErrorCode create_lfd_ksp(MPI_Comm comm, double rtol, KSP *ksp) {
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(comm, ksp));
  PetscCall(KSPSetOptionsPrefix(*ksp, "lfd_"));
  PetscCall(KSPSetType(*ksp, KSPFGMRES));
  PetscCall(KSPGMRESSetRestart(*ksp, 100));
  PetscCall(KSPSetPCSide(*ksp, PC_RIGHT));
  PetscCall(KSPSetTolerances(*ksp, rtol, 1e-300, PETSC_DEFAULT, 2000));
  PetscFunctionReturn(0);
}

// the ordering of the block graph by PETSc (MatGetOrdering on the block
// pattern as a scalar matrix): perm[new] = old block row
PetscErrorCode block_ordering(const BlockCsr &P, const char *type, std::vector<int> *perm) {
  Mat G;
  IS rperm, cperm;
  const PetscInt n = PetscInt(P.rows());
  PetscFunctionBeginUser;
  perm->clear();
  if (!std::strcmp(type, MATORDERINGNATURAL)) PetscFunctionReturn(0);
  // the block pattern as a scalar AIJ matrix on our own index arrays (no
  // insertion one entry at a time)
  std::vector<PetscInt> ia(P.row.begin(), P.row.end()), ja(P.col.begin(), P.col.end());
  std::vector<PetscScalar> one(ja.size(), 1.0);
  PetscCall(MatCreateSeqAIJWithArrays(PETSC_COMM_SELF, n, n, ia.data(), ja.data(), one.data(), &G));
  PetscCall(MatGetOrdering(G, type, &rperm, &cperm));
  const PetscInt *idx;
  PetscCall(ISGetIndices(rperm, &idx));
  perm->assign(idx, idx + n);
  PetscCall(ISRestoreIndices(rperm, &idx));
  PetscCall(ISDestroy(&rperm));
  PetscCall(ISDestroy(&cperm));
  PetscCall(MatDestroy(&G));
  PetscFunctionReturn(0);
}
} // namespace

namespace {
// the context of the sweep's convergence test: the KSP's own test (PETSc's
// default, or one chosen by -lfd_ksp_convergence_test), wrapped, and the
// solver that watches the reused PCs
struct SweepConvergence {
  FrequencySweepSolver *solver;
  PetscErrorCode (*test)(KSP, PetscInt, PetscReal, KSPConvergedReason *, void *);
  void *ctx;
  PetscErrorCode (*destroy)(void *);
};
PetscErrorCode destroy_sweep_convergence(void *ctx) {
  auto *c = static_cast<SweepConvergence *>(ctx);
  PetscFunctionBeginUser;
  if (c->destroy) PetscCall(c->destroy(c->ctx));
  delete c;
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode sweep_converged(KSP ksp, PetscInt it, PetscReal rnorm, KSPConvergedReason *reason, void *ctx) {
  auto *c = static_cast<SweepConvergence *>(ctx);
  PetscFunctionBeginUser;
  PetscCall(c->test(ksp, it, rnorm, reason, c->ctx));
  PetscCall(c->solver->convergence_step(it, rnorm, reason));
  PetscFunctionReturn(0);
}

// The KSP's convergence test plus the watch on reused PCs; after
// KSPSetFromOptions, so that it wraps the test the options chose
PetscErrorCode FrequencySweepSolver::watch_convergence(KSP ksp) {
  auto *c = new SweepConvergence{this, nullptr, nullptr, nullptr};
  PetscFunctionBeginUser;
  PetscCall(KSPGetAndClearConvergenceTest(ksp, &c->test, &c->ctx, &c->destroy));
  PetscCall(KSPSetConvergenceTest(ksp, sweep_converged, c, destroy_sweep_convergence));
  PetscFunctionReturn(0);
}

// Records the residual history of the solve; gives up a reused PC that has
// fallen behind the break-even pace (see the header).
PetscErrorCode FrequencySweepSolver::convergence_step(PetscInt it, PetscReal rnorm, KSPConvergedReason *reason) {
  PetscFunctionBeginUser;
  if (it == 0) probe_r0_ = rnorm, probe_best_ = rnorm, history_.clear();
  probe_best_ = std::min<double>(probe_best_, rnorm);
  history_.push_back(probe_r0_ > 0.0 ? probe_best_ / probe_r0_ : 0.0);
  constexpr PetscInt kFirstCheck = 4; // BiCGStab's residual is erratic over the first iterations
  if (!probing_ || *reason != KSP_CONVERGED_ITERATING || it < kFirstCheck || fresh_history_.size() < 2 ||
      probe_limit_ <= 0)
    PetscFunctionReturn(0);
  const double fresh_its = double(fresh_history_.size() - 1);
  const std::size_t j = std::size_t(double(it) * fresh_its / double(probe_limit_));
  if (j < fresh_history_.size() && history_.back() > fresh_history_[j]) {
    *reason = KSP_DIVERGED_ITS; // iterate() rebuilds the PC and goes on
  }
  PetscFunctionReturn(0);
}

bool FrequencySweepSolver::real_shifted() const {
  return rho_ == 0.0 && omega_ > 0.0 && omega_ <= opt_.real_below_omega && opt_.bilu_storage == IluStorage::Half;
}

double FrequencySweepSolver::pc_distance() const { return std::hypot(omega_ - pc_omega_, rho_ - pc_rho_); }

// sdeu's block ILU as the KSP's preconditioner (a PCSHELL on this solver)
PetscErrorCode FrequencySweepSolver::use_block_ilu(KSP ksp) {
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, this));
  PetscCall(PCShellSetSetUp(pc, bilu_setup));
  PetscCall(PCShellSetApply(pc, bilu_apply));
  PetscCall(PCShellSetName(pc, pc_name_.c_str()));
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::factor_block_ilu() {
  PetscFunctionBeginUser;
  try {
    // the values: P1's, or J's (lumped or not), in double or as float once J in double was let go
    const bool from_j = !lump_.empty() || !own_pc_matrix_;
    // P(ω) = J + iωV, or its real-shifted stand-in J + ωV (real factors)
    const bool real = real_shifted();
    const double sigma = real ? 0.0 : omega_, shift = real ? omega_ : rho_;
    if (from_j && !op_.holds_double()) {
      const FloatBlocks &f = op_.single_values();
      bilu_.factor(op_.matrix(), f.val.data(), f.lo.empty() ? nullptr : f.lo.data(), lump_.empty() ? nullptr : &lump_,
                   volume_, sigma, shift);
    } else if (lump_.empty()) bilu_.factor(pc_csr(), volume_, sigma, shift);
    else bilu_.factor(op_.matrix(), lump_, volume_, sigma, shift);
  } catch (const std::exception &e) {
    SETERRQ(comm_, PETSC_ERR_MAT_LU_ZRPVT, "%s (factors of J + (%g + %g i) V, at omega = %g)", e.what(),
            real_shifted() ? omega_ : rho_, real_shifted() ? 0.0 : omega_, omega_);
  }
  PetscCall(PetscInfo(nullptr, "block ILU at omega %g: %zu of %zu blocks kept (%.2f a row), %.1f MB\n", omega_,
                      bilu_.blocks(), bilu_.pattern_blocks(), double(bilu_.blocks()) / double(bilu_.rows()),
                      double(bilu_.bytes()) / 1e6));
  PetscFunctionReturn(0);
}

// factored here by a fallback (PCSetUp would skip a set-up whose operators
// did not change), the time counted as the solve's preconditioner set-up
PetscErrorCode FrequencySweepSolver::refactor_block_ilu(SolveStats *s) {
  PetscFunctionBeginUser;
  const double t0 = MPI_Wtime();
  PetscCall(factor_block_ilu());
  s->seconds_pc += MPI_Wtime() - t0;
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::apply_block_ilu(Vec x, Vec y) const {
  const PetscScalar *xx;
  PetscScalar *yy;
  PetscFunctionBeginUser;
  PetscInt len;
  PetscCall(VecGetLocalSize(x, &len));
  const std::size_t n = pc_csr().rows() * pc_csr().nv;
  const int m = int(std::size_t(len) / n); // 1, or the stacked modes
  PetscCall(VecGetArrayRead(x, &xx));
  PetscCall(VecGetArrayWrite(y, &yy));
  std::vector<const PetscScalar *> bs(m);
  std::vector<PetscScalar *> xs(m);
  for (int r = 0; r < m; ++r) bs[r] = xx + r * n, xs[r] = yy + r * n;
  bilu_.solve(bs.data(), xs.data(), m);
  PetscCall(VecRestoreArrayRead(x, &xx));
  PetscCall(VecRestoreArrayWrite(y, &yy));
  // a complex multiply and add per stored factor entry (PETSc counts complex operations)
  PetscCall(PetscLogFlops(2.0 * m * double(bilu_.blocks()) * pc_csr().nv * pc_csr().nv));
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::setup(MPI_Comm comm, BlockCsr J, BlockCsr P1, const std::vector<double> &p_diag,
                                           const std::vector<double> &volume, const SweepSolverOptions &o,
                                           bool pseudo_time, std::vector<int> lump, RankOneTerm rank_one,
                                           std::shared_ptr<const Halo> halo) {
  PC pc;
  PetscClassId id;
  PetscBool user_pc = PETSC_FALSE;
  PetscFunctionBeginUser;
  comm_ = comm;
  opt_ = o;
  volume_ = volume;
  PetscCall(PetscClassIdRegister("sdeu lfd", &id));
  PetscCall(PetscLogEventRegister("LfdPCSetUp", id, &ev_pc_));
  PetscCall(PetscLogEventRegister("LfdKSPSolve", id, &ev_solve_));
  PetscCall(PetscLogEventRegister("LfdGuess", id, &ev_guess_));
  const int nv = J.nv;
  halo_ = halo;
  PetscCall(op_.setup(comm, std::move(J), volume, std::move(rank_one), std::move(halo)));
  own_pc_matrix_ = P1.rows() > 0;
  P1_ = std::move(P1);
  lump_ = std::move(lump);
  pc_mat_omega_ = pc_mat_rho_ = 0.0;
  PetscCall(MatCreateVecs(op_.shifted(), &iV_, &r_));
  PetscScalar *d;
  PetscCall(VecGetArray(iV_, &d));
  for (std::size_t c = 0; c < volume.size(); ++c)
    for (int m = 0; m < nv; ++m) d[nv * c + m] = PetscScalar(0.0, volume[c]);
  PetscCall(VecRestoreArray(iV_, &d));

  // sdeu's block ILU unless the pseudo-time marching (SOR) or a PETSc
  // preconditioner (-lfd_pc_type) is asked for; PETSc's needs the assembled
  // complex preconditioning matrix
  PetscCall(PetscOptionsHasName(nullptr, "lfd_", "-pc_type", &user_pc));
  use_bilu_ = !pseudo_time && !user_pc;
  if (!use_bilu_ && opt_.real_below_omega > 0.0) {
    PetscCall(PetscPrintf(comm, "sdeu: note: -lfd_ilu_real_below %g applies to sdeu's block ILU, not to the "
                                "preconditioner chosen; ignored\n", o.real_below_k));
    opt_.real_below_omega = -1.0;
  }
  if (!use_bilu_) {
    if (!lump_.empty()) { // a PETSc preconditioner needs the values
      P1_ = lump_blocks(op_.matrix(), lump_, std::move(P1_));
      lump_.clear();
    }
    std::vector<PetscScalar> diag(p_diag.begin(), p_diag.end());
    PetscCall(flow_matrix_from_csr(comm, pc_csr(), diag.empty() ? nullptr : diag.data(), "lfd_", &pc_mat_,
                                   pseudo_time ? MATAIJ : nullptr, // PETSc's SOR needs AIJ
                                   halo_ ? &halo_->numbering() : nullptr));
  } else if (halo_) {
    // block Jacobi: this rank's diagonal block of the preconditioning matrix
    BlockCsr lumped = lump_.empty() ? BlockCsr() : lump_blocks(op_.matrix(), lump_, std::move(P1_));
    P1_ = square_part(lump_.empty() ? pc_csr() : lumped);
    lump_.clear();
    own_pc_matrix_ = true;
  }
  // J in float for the Krylov products; with sdeu's block ILU, which reads
  // J's float values too, J in double is let go (its hi + lo residue serves
  // the true residual): 6 bytes an entry instead of 12, and the factors
  // allocated next take its memory (LANN: 519 MB not touched again)
  op_.set_single_precision(o.single_operator, !use_bilu_);

  PetscCall(create_lfd_ksp(comm, o.rtol, &ksp_));
  PetscCall(KSPGetPC(ksp_, &pc));
  std::string pc_name;
  if (use_bilu_) {
    // the fill level and ordering through PETSc's own ILU option names
    PetscInt levels = o.bilu_levels;
    char ordering[64];
    PetscCall(PetscStrncpy(ordering, o.bilu_ordering.c_str(), sizeof ordering));
    PetscCall(PetscOptionsGetInt(nullptr, "lfd_", "-pc_factor_levels", &levels, nullptr));
    PetscCall(PetscOptionsGetString(nullptr, "lfd_", "-pc_factor_mat_ordering_type", ordering, sizeof ordering, nullptr));
    PetscCheck(levels >= 0 && levels <= 20, comm, PETSC_ERR_ARG_OUTOFRANGE,
               "-lfd_pc_factor_levels %" PetscInt_FMT ": the fill level of the block ILU must be 0 to 20", levels);
    PetscErrorCode (*known)(Mat, MatOrderingType, IS *, IS *) = nullptr;
    PetscCall(MatInitializePackage());
    PetscCall(PetscFunctionListFind(MatOrderingList, ordering, &known));
    PetscCheck(known, comm, PETSC_ERR_ARG_UNKNOWN_TYPE,
               "-lfd_pc_factor_mat_ordering_type %s: not a cell ordering (natural, rcm, nd, 1wd, qmd, rowlength, amd, ...)", ordering);
    if (opt_.real_below_omega > 0.0 && !(o.bilu_storage == IluStorage::Half && nv == 5)) {
      // like a case file's other ILU options under a PC that does not read them: a note
      PetscCall(PetscPrintf(comm, "sdeu: note: -lfd_ilu_real_below %g: real-shifted factors need 5x5 blocks (3D) and "
                                  "-lfd_ilu_precision half, whose real factors have storage and solves of their own "
                                  "(here %dx%d blocks, %s factors); ignored\n",
                            o.real_below_k, nv, nv, ilu_storage_name(o.bilu_storage)));
      opt_.real_below_omega = -1.0;
    }
    std::vector<int> perm;
    PetscCall(block_ordering(pc_csr(), ordering, &perm));
    try {
      bilu_.analyse(pc_csr(), int(levels), perm, o.bilu_storage);
      bilu_.set_relaxation(o.bilu_relax);
      bilu_.set_drop_tolerance(o.bilu_drop);
      bilu_fill_ = int(levels), bilu_perm_ = perm;
    } catch (const std::exception &e) {
      SETERRQ(comm, PETSC_ERR_ARG_WRONG, "%s", e.what());
    }
    char relax_text[32], drop_text[64];
    std::snprintf(relax_text, sizeof relax_text, "%g", o.bilu_relax);
    std::snprintf(drop_text, sizeof drop_text, ", fill blocks below %g of the diagonal dropped", o.bilu_drop);
    char real_text[32];
    std::snprintf(real_text, sizeof real_text, "%.4g", o.real_below_k);
    pc_name = "sdeu block ILU(" + std::to_string(levels) + "), " +
              (o.bilu_storage == IluStorage::Half ? "bfloat16" : ilu_storage_name(o.bilu_storage)) +
              "-precision factors, " + ordering + " ordering" +
              (o.bilu_relax > 0.0 ? std::string(", relaxed MILU ") + relax_text : std::string()) +
              (o.bilu_drop > 0.0 ? drop_text : "") +
              (opt_.real_below_omega > 0.0 ? std::string(", real factors of J + omega V at k_red <= ") + real_text : std::string());
    if (halo_) {
      PetscMPIInt size;
      PetscCallMPI(MPI_Comm_size(comm, &size));
      pc_name = "block Jacobi over " + std::to_string(size) + " ranks, on each " + pc_name;
    }
    pc_name_ = pc_name;
    PetscCall(use_block_ilu(ksp_));
  } else {
    PetscCall(PCSetType(pc, PCILU));
    PetscCall(PCFactorSetLevels(pc, 2));
  }
  if (pseudo_time) {
    PetscCall(KSPSetType(ksp_, KSPRICHARDSON));
    PetscCall(KSPSetPCSide(ksp_, PC_LEFT));
    PetscCall(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
    PetscCall(PCSetType(pc, PCSOR));
    PetscCall(PCSORSetSymmetric(pc, SOR_LOCAL_SYMMETRIC_SWEEP));
    PetscCall(KSPSetTolerances(ksp_, o.rtol, 1e-300, PETSC_DEFAULT, 200000));
    PetscCall(KSPMonitorSet(ksp_, keep_general_richardson, nullptr, nullptr));
  }
  PetscCall(KSPSetOperators(ksp_, op_.shifted(), pc_matrix()));
  PetscCall(KSPSetFromOptions(ksp_));
  if (!pseudo_time) PetscCall(watch_convergence(ksp_));
  if (pseudo_time) { // the paper's method is the Richardson iteration; a case file's Krylov choice does not apply
    PetscBool richardson;
    PetscCall(PetscObjectTypeCompare((PetscObject)ksp_, KSPRICHARDSON, &richardson));
    if (!richardson) {
      KSPType kt;
      PetscCall(KSPGetType(ksp_, &kt));
      PetscCall(PetscPrintf(comm, "sdeu: note: -lfd_pseudo_time marches by Richardson iteration; -lfd_ksp_type %s ignored\n", kt));
      PetscCall(KSPSetType(ksp_, KSPRICHARDSON));
      PetscCall(KSPSetPCSide(ksp_, PC_LEFT));
      PetscCall(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
    }
  }
  PetscCall(KSPGetTolerances(ksp_, nullptr, nullptr, nullptr, &max_its_));
  // Sweep reuse is for factorizations; SOR reads the matrix at every sweep.
  if (pseudo_time && opt_.policy == ReusePolicy::Sweep) opt_.policy = ReusePolicy::Frequency;
  PetscCall(guess_.setup(op_.jacobian(), iV_, o.guess_basis));
  KSPType kt;
  PCType pt;
  PetscCall(KSPGetType(ksp_, &kt));
  PetscCall(PCGetType(pc, &pt));
  if (!use_bilu_) pc_name = pt ? pt : "none";
  description_ = std::string(pseudo_time ? "pseudo-time: " : "") +
                 kt + " + " + pc_name + ", reuse " + reuse_policy_name(opt_.policy) +
                 (o.single_operator ? ", single-precision operator" : "");
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::create_vectors(Vec *x, Vec *b) const {
  PetscFunctionBeginUser;
  PetscCall(MatCreateVecs(op_.shifted(), x, b));
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::set_frequency(double omega, int frequencies_left) {
  PetscFunctionBeginUser;
  PetscCall(set_shift(0.0, omega, frequencies_left));
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::set_shift(double rho, double omega, int frequencies_left) {
  PetscFunctionBeginUser;
  // the iterations of the frequency just finished
  if (freq_its_ > 0 && !freq_rebuilt_) {
    if (freq_built_) built_freq_its_ = freq_its_, last_excess_ = 0;
    else if (built_freq_its_ >= 0) last_excess_ = std::max(0, freq_its_ - built_freq_its_);
  }
  freq_its_ = 0;
  freq_built_ = freq_rebuilt_ = false;
  op_.set_shift(rho, omega);
  // the shell operator's values changed: assembling it gives it a new state,
  // which makes PCSetUp refactor (the block ILU's P(ω) is that operator's)
  for (Mat A : {op_.shifted(), stacked_op_})
    if (A) {
      PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
      PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
    }
  // the diagonal moves from (ρ_old + iω_old) V to (ρ + iω) V: iV times
  // (ω − ω_old) − i(ρ − ρ_old)
  if (pc_mat_) {
    PetscCall(VecCopy(iV_, r_));
    PetscCall(VecScale(r_, PetscScalar(omega - pc_mat_omega_, -(rho - pc_mat_rho_))));
    PetscCall(MatDiagonalSet(pc_mat_, r_, ADD_VALUES));
    pc_mat_omega_ = omega, pc_mat_rho_ = rho;
  }
  new_frequency_ = true;
  last_frequency_ = frequencies_left == 1;
  omega_ = omega, rho_ = rho;
  if (opt_.policy != ReusePolicy::Sweep) stale_ = true;
  // look-ahead: renew a degrading PC before the frequencies still to come
  if (opt_.policy == ReusePolicy::Sweep && !stale_ && opt_.rebuild_iterations == 0 && frequencies_left > 0 &&
      seconds_per_it_ > 0.0 && double(last_excess_) * frequencies_left > seconds_setup_ / seconds_per_it_)
    stale_ = true;
  // memory: a PC was given up at twice this distance from its shift or
  // closer. Half, not the distance itself: the steps of a sweep are alike but
  // not equal (the 64A010's k_red 0.05, 0.1, 0.15, 0.202, 0.25), a reuse that
  // did not pay at a step of 0.05 will hardly pay at one of 0.048, and every
  // probe costs iterations.
  if (opt_.policy == ReusePolicy::Sweep && !stale_ && pc_distance() >= 0.5 * reuse_fail_distance_) stale_ = true;
  PetscFunctionReturn(0);
}

PetscInt FrequencySweepSolver::reuse_limit() const {
  if (opt_.rebuild_iterations > 0) return std::min<PetscInt>(max_its_, opt_.rebuild_iterations);
  if (fresh_its_ < 0 || !(seconds_per_it_ > 0.0)) return max_its_;
  const double setup_its = seconds_setup_ / seconds_per_it_;
  return std::min<PetscInt>(max_its_, PetscInt(fresh_its_ + setup_its) + 1);
}

PetscErrorCode FrequencySweepSolver::solve(Vec b, Vec x, SolveStats *s) {
  PetscFunctionBeginUser;
  PetscCall(solve_one(b, x, s, true));
  PetscFunctionReturn(0);
}

// keep: x goes into the guesses' basis (not after the sweep's last solve)
PetscErrorCode FrequencySweepSolver::solve_one(Vec b, Vec x, SolveStats *s, bool keep) {
  PetscReal nb;
  PetscFunctionBeginUser;
  *s = SolveStats{};
  PetscCall(VecNorm(b, NORM_2, &nb));
  PetscCall(PetscLogEventBegin(ev_guess_, 0, 0, 0, 0));
  PetscCall(guess_.guess(omega_, b, x, &s->guess_residual, rho_));
  PetscCall(PetscLogEventEnd(ev_guess_, 0, 0, 0, 0));
  auto true_residual = [&](double *res) -> PetscErrorCode {
    PetscReal nr;
    PetscFunctionBeginUser;
    PetscCall(op_.apply(op_.frequency(), x, r_, op_.real_shift(), true)); // J in double (or hi + lo)
    PetscCall(VecAYPX(r_, -1.0, b));
    PetscCall(VecNorm(r_, NORM_2, &nr));
    *res = nb > 0 ? nr / nb : nr;
    PetscFunctionReturn(0);
  };
  PetscCall(iterate(ksp_, op_.shifted(), pc_matrix(), b, x, guess_.size() > 0, true_residual, s));
  if (keep) PetscCall(guess_.add(x));
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::solve_modes(int m, const Vec *b, Vec *x, SolveStats *s) {
  PetscFunctionBeginUser;
  if (m == 1 || !use_bilu_ || !opt_.stack_modes) {
    // the next mode of this frequency starts from the ones before it
    for (int r = 0; r < m; ++r) PetscCall(solve_one(b[r], x[r], &s[r], !(last_frequency_ && r == m - 1)));
    PetscFunctionReturn(0);
  }
  PetscCall(solve_stacked(m, b, x, s));
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::create_stacked(int m) {
  PetscReal rtol, abstol, dtol;
  PetscFunctionBeginUser;
  stacked_m_ = m;
  PetscCall(op_.create_stacked(m, &stacked_op_));
  PetscCall(MatCreateVecs(stacked_op_, &stacked_x_, &stacked_b_));
  PetscCall(create_lfd_ksp(comm_, opt_.rtol, &stacked_ksp_));
  PetscCall(use_block_ilu(stacked_ksp_));
  PetscCall(KSPSetOperators(stacked_ksp_, stacked_op_, stacked_op_));
  PetscCall(KSPSetFromOptions(stacked_ksp_));
  PetscCall(watch_convergence(stacked_ksp_));
  // each mode's right-hand side is scaled to norm 1, so ‖R‖ ≤ (rtol/√m)·‖B‖
  // = rtol bounds every mode's ‖r‖/‖b‖ by rtol
  PetscCall(KSPGetTolerances(stacked_ksp_, &rtol, &abstol, &dtol, nullptr));
  PetscCall(KSPSetTolerances(stacked_ksp_, rtol / std::sqrt(double(m)), abstol, dtol, max_its_));
  new_frequency_ = true; // the stacked KSP sees the operators for the first time
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::solve_stacked(int m, const Vec *b, Vec *x, SolveStats *s) {
  PetscFunctionBeginUser;
  if (!stacked_ksp_) PetscCall(create_stacked(m));
  PetscCheck(m == stacked_m_, comm_, PETSC_ERR_ARG_WRONG, "%d modes at this frequency, %d at the first", m, stacked_m_);
  PetscInt n;
  PetscCall(VecGetLocalSize(b[0], &n));
  std::vector<PetscReal> nb(m);
  PetscScalar *B, *X;
  PetscCall(VecGetArrayWrite(stacked_b_, &B));
  PetscCall(VecGetArrayWrite(stacked_x_, &X));
  for (int r = 0; r < m; ++r) {
    s[r] = SolveStats{};
    PetscCall(VecNorm(b[r], NORM_2, &nb[r]));
    PetscCall(PetscLogEventBegin(ev_guess_, 0, 0, 0, 0));
    PetscCall(guess_.guess(omega_, b[r], x[r], &s[r].guess_residual, rho_));
    PetscCall(PetscLogEventEnd(ev_guess_, 0, 0, 0, 0));
    const PetscReal scale = nb[r] > 0 ? 1.0 / nb[r] : 1.0;
    const PetscScalar *bb, *xx;
    PetscCall(VecGetArrayRead(b[r], &bb));
    PetscCall(VecGetArrayRead(x[r], &xx));
    for (PetscInt i = 0; i < n; ++i) B[r * n + i] = scale * bb[i], X[r * n + i] = scale * xx[i];
    PetscCall(VecRestoreArrayRead(b[r], &bb));
    PetscCall(VecRestoreArrayRead(x[r], &xx));
  }
  PetscCall(VecRestoreArrayWrite(stacked_b_, &B));
  PetscCall(VecRestoreArrayWrite(stacked_x_, &X));
  // unscale into x[r]; every mode's own true residual, the worst decides
  auto true_residual = [&](double *res) -> PetscErrorCode {
    const PetscScalar *XX;
    PetscFunctionBeginUser;
    *res = 0.0;
    PetscCall(VecGetArrayRead(stacked_x_, &XX));
    for (int r = 0; r < m; ++r) {
      PetscScalar *xx;
      PetscReal nr;
      const PetscReal scale = nb[r] > 0 ? nb[r] : 1.0;
      PetscCall(VecGetArrayWrite(x[r], &xx));
      for (PetscInt i = 0; i < n; ++i) xx[i] = scale * XX[r * n + i];
      PetscCall(VecRestoreArrayWrite(x[r], &xx));
      PetscCall(op_.apply(op_.frequency(), x[r], r_, op_.real_shift(), true)); // J in double (or hi + lo)
      PetscCall(VecAYPX(r_, -1.0, b[r]));
      PetscCall(VecNorm(r_, NORM_2, &nr));
      s[r].true_residual = nb[r] > 0 ? nr / nb[r] : nr;
      *res = std::max(*res, s[r].true_residual);
    }
    PetscCall(VecRestoreArrayRead(stacked_x_, &XX));
    PetscFunctionReturn(0);
  };
  SolveStats all;
  PetscCall(iterate(stacked_ksp_, stacked_op_, stacked_op_, stacked_b_, stacked_x_, guess_.size() > 0, true_residual, &all));
  for (int r = 0; r < m; ++r) {
    const double res = s[r].true_residual, guess = s[r].guess_residual;
    s[r] = all;
    s[r].true_residual = res, s[r].guess_residual = guess;
    s[r].preconditioner_built = all.preconditioner_built && r == 0; // one PC for the stacked modes
    s[r].seconds_pc /= m, s[r].seconds_ksp /= m;
    if (!last_frequency_) PetscCall(guess_.add(x[r]));
  }
  PetscFunctionReturn(0);
}

// One Krylov solve of A x = b (one mode, or the stacked modes) under the
// reuse policy: the PC kept or rebuilt, a reused one given a bounded number of
// iterations and rebuilt at this frequency when they do not suffice (the
// solve then continues from the current iterate); the true residual checked.
PetscErrorCode FrequencySweepSolver::iterate(KSP ksp, Mat A, Mat P, Vec b, Vec x, bool nonzero,
                                             const std::function<PetscErrorCode(double *)> &true_residual,
                                             SolveStats *s) {
  PC pc;
  PetscReal rtol, abstol, dtol;
  PetscFunctionBeginUser;
  if (opt_.policy == ReusePolicy::None) stale_ = true;
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(KSPGetTolerances(ksp, &rtol, &abstol, &dtol, nullptr));
  for (int attempt = 0; attempt < 2; ++attempt) {
    // operators changed in place (new frequency): tell KSP, keep or rebuild the PC
    PetscCall(KSPSetReusePreconditioner(ksp, stale_ ? PETSC_FALSE : PETSC_TRUE));
    if (new_frequency_ || stale_) PetscCall(KSPSetOperators(ksp, A, P));
    new_frequency_ = false;
    if (stale_) {
      double t0 = MPI_Wtime();
      PetscCall(PetscLogEventBegin(ev_pc_, 0, 0, 0, 0));
      PetscCall(KSPSetUp(ksp));
      PetscCall(PCSetUp(pc));
      PetscCall(PetscLogEventEnd(ev_pc_, 0, 0, 0, 0));
      // the slowest rank's time: every rank must take the same reuse decisions
      // (iteration limits, rebuilds), or the collective Krylov steps deadlock
      seconds_setup_ = MPI_Wtime() - t0;
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &seconds_setup_, 1, MPI_DOUBLE, MPI_MAX, comm_));
      s->seconds_pc += seconds_setup_;
      s->preconditioner_built = true;
      stale_ = false;
      pc_omega_ = omega_, pc_rho_ = rho_;
      if (attempt == 0 && freq_its_ == 0) freq_built_ = true;
      else freq_rebuilt_ = true;
    }
    // a PC from another frequency gets a bounded number of iterations
    const bool reused = pc_omega_ != omega_ || pc_rho_ != rho_;
    PetscCall(KSPSetTolerances(ksp, rtol, abstol, dtol, reused ? reuse_limit() : max_its_));
    PetscCall(KSPSetInitialGuessNonzero(ksp, nonzero ? PETSC_TRUE : PETSC_FALSE));
    // the early give-up only against the break-even count (not a user's -lfd_reuse_max_its)
    probing_ = reused && opt_.rebuild_iterations == 0;
    probe_limit_ = reuse_limit();
    double t0 = MPI_Wtime();
    PetscCall(PetscLogEventBegin(ev_solve_, 0, 0, 0, 0));
    PetscCall(KSPSolve(ksp, b, x));
    PetscCall(PetscLogEventEnd(ev_solve_, 0, 0, 0, 0));
    probing_ = false;
    double t_ksp = MPI_Wtime() - t0;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &t_ksp, 1, MPI_DOUBLE, MPI_MAX, comm_)); // as seconds_setup_
    s->seconds_ksp += t_ksp;
    PetscInt its;
    KSPConvergedReason reason;
    PetscCall(KSPGetIterationNumber(ksp, &its));
    PetscCall(KSPGetConvergedReason(ksp, &reason));
    s->iterations += int(its);
    if (use_bilu_) s->real_preconditioner = bilu_.real_factors();
    PetscCall(true_residual(&s->true_residual));
    const bool ok = reason > 0 && s->true_residual <= 10.0 * opt_.rtol;
    if (ok && !reused && attempt == 0 && its > 0) {
      fresh_its_ = int(its), seconds_per_it_ = t_ksp / double(its);
      fresh_history_ = history_;
    }
    if (ok) break;
    // the single-precision operator converged, but its rounding keeps the
    // true residual (J in double, or hi + lo) above a tight tolerance
    // (-lfd_rtol 1e-9, say): J in double from here on (restored from hi + lo
    // if it was let go), continuing from the current iterate
    if (op_.single_precision() && reason > 0 && !PetscIsNanReal(s->true_residual)) {
      op_.set_single_precision(false);
      s->operator_fallback = true;
      nonzero = true;
      --attempt; // once: the operator is double now
      continue;
    }
    // real-shifted factors (-lfd_ilu_real_below) that failed: the complex
    // factors of J + iωV at this frequency and above it (the frequencies
    // below keep the real ones), from a zero start
    if (!reused && use_bilu_ && real_shifted()) {
      PetscCall(PetscPrintf(comm_, "sdeu lfd: the real-shifted block ILU did not converge (%s after %d iterations, "
                                   "true residual %.3e); factored again with the shift i omega V\n",
                            KSPConvergedReasons[reason], int(its), s->true_residual));
      opt_.real_below_omega = std::nextafter(omega_, 0.0); // this frequency and those above it
      PetscCall(refactor_block_ilu(s));
      s->real_fallback = true;
      nonzero = false;
      --attempt;
      continue;
    }
    // a fresh block ILU with single or bfloat16 factors that failed (the fast
    // setting can stall or diverge on a right-hand side it meets rarely: the
    // plunge at k = 0 on a deformed grid, the fine transonic grid at low k):
    // the same ILU with factors in double, once, from a zero start
    if (!reused && use_bilu_ && opt_.bilu_storage != IluStorage::Double) {
      PetscCall(PetscPrintf(comm_, "sdeu lfd: the block ILU with %s factors did not converge (%s after %d iterations, "
                                   "true residual %.3e); factored again in double\n",
                            opt_.bilu_storage == IluStorage::Half ? "bfloat16" : "single-precision",
                            KSPConvergedReasons[reason], int(its), s->true_residual));
      try {
        bilu_.analyse(pc_csr(), bilu_fill_, bilu_perm_, IluStorage::Double);
      } catch (const std::exception &e) {
        SETERRQ(comm_, PETSC_ERR_ARG_WRONG, "%s", e.what());
      }
      opt_.bilu_storage = IluStorage::Double;
      PetscCall(refactor_block_ilu(s));
      s->ilu_fallback = true;
      nonzero = false;
      --attempt;
      continue;
    }
    // a reused preconditioner that was not good enough: rebuild it at this
    // frequency and go on from the current iterate
    if (!reused || PetscIsNanReal(s->true_residual)) {
      // a Krylov method that is not flexible, with the block ILU applied in
      // float, stops near 1e-6 although its own residual estimate converged
      KSPType type;
      PetscBool flexible = PETSC_FALSE;
      PetscCall(KSPGetType(ksp, &type));
      PetscCall(PetscStrInList(type, "fgmres,fbcgs,fbcgsr,gcr,fcg,pipefgmres,pipegcr,pipefcg", ',', &flexible));
      const bool float_pc = use_bilu_ && opt_.bilu_storage != IluStorage::Double;
      SETERRQ(comm_, PETSC_ERR_NOT_CONVERGED,
              "frequency-domain linear solve did not converge (%s after %d iterations, true residual %.3e)%s",
              KSPConvergedReasons[reason], int(its), s->true_residual,
              reason > 0 && float_pc && !flexible
                  ? ": with the block ILU in single or half precision (float arithmetic), use a flexible Krylov "
                    "method (-lfd_ksp_type fgmres or fbcgs) or -lfd_ilu_precision double"
                  : "");
    }
    // remembered: reuse stops paying this far from the PC's shift
    reuse_fail_distance_ = std::min(reuse_fail_distance_, pc_distance());
    s->reuse_abandoned = true;
    stale_ = true;
    nonzero = true;
  }
  freq_its_ += s->iterations;
  PetscFunctionReturn(0);
}

} // namespace sdeu
