#include "precond/frequency_sweep_solver.hpp"

#include <algorithm>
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
  MatDestroy(&pc_mat_);
  VecDestroy(&iV_);
  VecDestroy(&r_);
}

PetscErrorCode FrequencySweepSolver::setup(MPI_Comm comm, BlockCsr J, const std::vector<double> &volume,
                                           const SweepSolverOptions &o, Mat *P, bool first_order, bool pseudo_time) {
  PC pc;
  PetscClassId id;
  PetscFunctionBeginUser;
  comm_ = comm;
  opt_ = o;
  PetscCall(PetscClassIdRegister("sdeu lfd", &id));
  PetscCall(PetscLogEventRegister("LfdPCSetUp", id, &ev_pc_));
  PetscCall(PetscLogEventRegister("LfdKSPSolve", id, &ev_solve_));
  PetscCall(PetscLogEventRegister("LfdGuess", id, &ev_guess_));
  const int nv = J.nv;
  PetscCall(op_.setup(comm, std::move(J), volume));
  first_order_ = first_order;
  pc_mat_ = *P, *P = nullptr;
  pc_mat_omega_ = 0.0;
  PetscCall(MatCreateVecs(pc_mat_, &iV_, &r_));
  PetscScalar *d;
  PetscCall(VecGetArray(iV_, &d));
  for (std::size_t c = 0; c < volume.size(); ++c)
    for (int m = 0; m < nv; ++m) d[nv * c + m] = PetscScalar(0.0, volume[c]);
  PetscCall(VecRestoreArray(iV_, &d));

  PetscCall(KSPCreate(comm, &ksp_));
  PetscCall(KSPSetOptionsPrefix(ksp_, "lfd_"));
  PetscCall(KSPSetType(ksp_, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp_, 100));
  PetscCall(KSPSetPCSide(ksp_, PC_RIGHT)); // the Krylov residual is then the true residual
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PCSetType(pc, PCILU));
  PetscCall(PCFactorSetLevels(pc, 2));
  PetscCall(KSPSetTolerances(ksp_, o.rtol, 1e-300, PETSC_DEFAULT, 2000));
  if (pseudo_time) {
    PetscCall(KSPSetType(ksp_, KSPRICHARDSON));
    PetscCall(KSPSetPCSide(ksp_, PC_LEFT));
    PetscCall(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
    PetscCall(PCSetType(pc, PCSOR));
    PetscCall(PCSORSetSymmetric(pc, SOR_LOCAL_SYMMETRIC_SWEEP));
    PetscCall(KSPSetTolerances(ksp_, o.rtol, 1e-300, PETSC_DEFAULT, 200000));
    PetscCall(KSPMonitorSet(ksp_, keep_general_richardson, nullptr, nullptr));
  }
  PetscCall(KSPSetOperators(ksp_, op_.shifted(), pc_mat_));
  PetscCall(KSPSetFromOptions(ksp_));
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
  description_ = std::string(pseudo_time ? "pseudo-time: " : first_order_ ? "first-order preconditioning matrix: " : "") + kt + " + " + (pt ? pt : "none") + ", reuse " +
                 reuse_policy_name(o.policy);
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::create_vectors(Vec *x, Vec *b) const {
  PetscFunctionBeginUser;
  PetscCall(MatCreateVecs(pc_mat_, x, b));
  PetscFunctionReturn(0);
}

PetscErrorCode FrequencySweepSolver::set_frequency(double omega, int frequencies_left) {
  PetscFunctionBeginUser;
  // the iterations of the frequency just finished
  if (freq_its_ > 0 && !freq_rebuilt_) {
    if (freq_built_) built_freq_its_ = freq_its_, last_excess_ = 0;
    else if (built_freq_its_ >= 0) last_excess_ = std::max(0, freq_its_ - built_freq_its_);
  }
  freq_its_ = 0;
  freq_built_ = freq_rebuilt_ = false;
  op_.set_frequency(omega);
  // the imaginary diagonal moves from ω_old V to ω V; the real part is untouched
  PetscCall(VecCopy(iV_, r_));
  PetscCall(VecScale(r_, PetscScalar(omega - pc_mat_omega_)));
  PetscCall(MatDiagonalSet(pc_mat_, r_, ADD_VALUES));
  pc_mat_omega_ = omega;
  new_frequency_ = true;
  omega_ = omega;
  if (opt_.policy != ReusePolicy::Sweep) stale_ = true;
  // look-ahead: renew a degrading PC before the frequencies still to come
  if (opt_.policy == ReusePolicy::Sweep && !stale_ && opt_.rebuild_iterations == 0 && frequencies_left > 0 &&
      seconds_per_it_ > 0.0 && double(last_excess_) * frequencies_left > seconds_setup_ / seconds_per_it_)
    stale_ = true;
  PetscFunctionReturn(0);
}

PetscInt FrequencySweepSolver::reuse_limit() const {
  if (opt_.rebuild_iterations > 0) return std::min<PetscInt>(max_its_, opt_.rebuild_iterations);
  if (fresh_its_ < 0 || !(seconds_per_it_ > 0.0)) return max_its_;
  const double setup_its = seconds_setup_ / seconds_per_it_;
  return std::min<PetscInt>(max_its_, PetscInt(fresh_its_ + setup_its) + 1);
}

PetscErrorCode FrequencySweepSolver::solve(Vec b, Vec x, SolveStats *s) {
  PC pc;
  PetscReal rtol, abstol, dtol, nb;
  PetscFunctionBeginUser;
  *s = SolveStats{};
  if (opt_.policy == ReusePolicy::None) stale_ = true;
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(KSPGetTolerances(ksp_, &rtol, &abstol, &dtol, nullptr));
  PetscCall(VecNorm(b, NORM_2, &nb));

  PetscCall(PetscLogEventBegin(ev_guess_, 0, 0, 0, 0));
  PetscCall(guess_.guess(omega_, b, x, &s->guess_residual));
  PetscCall(PetscLogEventEnd(ev_guess_, 0, 0, 0, 0));
  bool nonzero = guess_.size() > 0;

  for (int attempt = 0; attempt < 2; ++attempt) {
    // operators changed in place (new frequency): tell KSP, keep or rebuild the PC
    PetscCall(KSPSetReusePreconditioner(ksp_, stale_ ? PETSC_FALSE : PETSC_TRUE));
    if (new_frequency_ || stale_) PetscCall(KSPSetOperators(ksp_, op_.shifted(), pc_mat_));
    new_frequency_ = false;
    if (stale_) {
      double t0 = MPI_Wtime();
      PetscCall(PetscLogEventBegin(ev_pc_, 0, 0, 0, 0));
      PetscCall(KSPSetUp(ksp_));
      PetscCall(PCSetUp(pc));
      PetscCall(PetscLogEventEnd(ev_pc_, 0, 0, 0, 0));
      seconds_setup_ = MPI_Wtime() - t0;
      s->seconds_pc += seconds_setup_;
      s->preconditioner_built = true;
      stale_ = false;
      pc_omega_ = omega_;
      if (attempt == 0 && freq_its_ == 0) freq_built_ = true;
      else freq_rebuilt_ = true;
    }
    // a PC from another frequency gets a bounded number of iterations
    const bool reused = pc_omega_ != omega_;
    PetscCall(KSPSetTolerances(ksp_, rtol, abstol, dtol, reused ? reuse_limit() : max_its_));
    PetscCall(KSPSetInitialGuessNonzero(ksp_, nonzero ? PETSC_TRUE : PETSC_FALSE));
    double t0 = MPI_Wtime();
    PetscCall(PetscLogEventBegin(ev_solve_, 0, 0, 0, 0));
    PetscCall(KSPSolve(ksp_, b, x));
    PetscCall(PetscLogEventEnd(ev_solve_, 0, 0, 0, 0));
    const double t_ksp = MPI_Wtime() - t0;
    s->seconds_ksp += t_ksp;
    PetscInt its;
    KSPConvergedReason reason;
    PetscCall(KSPGetIterationNumber(ksp_, &its));
    PetscCall(KSPGetConvergedReason(ksp_, &reason));
    s->iterations += int(its);
    // true residual
    PetscReal nr;
    PetscCall(MatMult(op_.shifted(), x, r_));
    PetscCall(VecAYPX(r_, -1.0, b));
    PetscCall(VecNorm(r_, NORM_2, &nr));
    s->true_residual = nb > 0 ? nr / nb : nr;
    const bool ok = reason > 0 && s->true_residual <= 10.0 * opt_.rtol;
    if (ok && !reused && attempt == 0 && its > 0) fresh_its_ = int(its), seconds_per_it_ = t_ksp / double(its);
    if (ok) break;
    // a reused preconditioner that was not good enough: rebuild it at this
    // frequency and go on from the current iterate
    PetscCheck(reused && !PetscIsNanReal(nr), comm_, PETSC_ERR_NOT_CONVERGED,
               "frequency-domain linear solve did not converge (%s after %d iterations, true residual %.3e)",
               KSPConvergedReasons[reason], int(its), s->true_residual);
    stale_ = true;
    nonzero = true;
  }
  freq_its_ += s->iterations;
  PetscCall(guess_.add(x));
  PetscFunctionReturn(0);
}

} // namespace sdeu
