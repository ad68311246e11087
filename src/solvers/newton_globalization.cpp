#include "solvers/newton_globalization.hpp"

#include <algorithm>
#include <cmath>

namespace sdeu {

PetscErrorCode merit_line_search(const LineSearchOptions &o, double omega0, double phi0, double slope,
                                 const MeritFunction &phi, LineSearchResult *res) {
  PetscFunctionBeginUser;
  *res = LineSearchResult();
  // an ascent direction (a linear solve that failed) cannot be backtracked
  if (!(slope < 0.0) || !(omega0 > 0.0)) PetscFunctionReturn(0);
  const double g0 = phi0 * phi0;
  double omega = omega0;
  for (int cut = 0; cut <= o.max_cuts; ++cut) {
    double f;
    PetscCall(phi(omega, &f));
    if (std::isfinite(f) && f * f <= g0 + o.armijo * omega * slope) {
      res->omega = omega;
      res->phi = f;
      res->cuts = cut;
      res->accepted = true;
      PetscFunctionReturn(0);
    }
    // minimiser of the quadratic through g(0), g'(0) and g(ω); halving after
    // a domain error
    double next = 0.5 * omega;
    if (std::isfinite(f)) {
      const double curvature = f * f - g0 - slope * omega;
      if (curvature > 0.0) next = -slope * omega * omega / (2.0 * curvature);
    }
    omega = std::clamp(next, o.shrink_min * omega, o.shrink_max * omega);
  }
  res->cuts = o.max_cuts;
  PetscFunctionReturn(0);
}

PetscErrorCode linear_step_model(KSP ksp, Vec x, const std::vector<double> &R, const PetscScalar *diag, int nv,
                                 LinearStep *step) {
  Mat A;
  Vec Ax;
  const PetscScalar *ax, *xx;
  PetscFunctionBeginUser;
  PetscCall(KSPGetOperators(ksp, &A, nullptr));
  PetscCall(VecDuplicate(x, &Ax));
  PetscCall(MatMult(A, x, Ax));
  PetscCall(VecGetArrayRead(Ax, &ax));
  PetscCall(VecGetArrayRead(x, &xx));
  // the vectors' own rows: on a rank's part of a distributed problem R has
  // ghost rows past them (zero; parallel/distributed_problem.hpp)
  PetscInt n;
  PetscCall(VecGetLocalSize(x, &n));
  step->Ddq.assign(R.size(), 0.0);
  double rA = 0.0, lin2 = 0.0, model2 = 0.0, r2 = 0.0;
  for (std::size_t i = 0; i < std::size_t(n); ++i) {
    const double a = PetscRealPart(ax[i]);
    if (diag) step->Ddq[i] = PetscRealPart(diag[i / nv] * xx[i]);
    rA += R[i] * a;
    lin2 += (a + R[i]) * (a + R[i]);
    model2 += (a - step->Ddq[i] + R[i]) * (a - step->Ddq[i] + R[i]);
    r2 += R[i] * R[i];
  }
  PetscCall(VecRestoreArrayRead(x, &xx));
  PetscCall(VecRestoreArrayRead(Ax, &ax));
  PetscCall(VecDestroy(&Ax));
  double sums[4] = {rA, lin2, model2, r2};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPI_DOUBLE, MPI_SUM, PetscObjectComm((PetscObject)ksp)));
  rA = sums[0], lin2 = sums[1], model2 = sums[2], r2 = sums[3];
  step->slope = 2.0 * rA;
  step->achieved = std::sqrt(lin2 / r2);
  step->newton_model = std::sqrt(model2 / r2);
  PetscReal rtol;
  PetscCall(KSPGetTolerances(ksp, &rtol, nullptr, nullptr, nullptr));
  step->eta = rtol;
  PetscCall(KSPGetConvergedReason(ksp, &step->reason));
  PetscFunctionReturn(0);
}

double pseudo_time_merit(const std::vector<double> &R_trial, double omega, const std::vector<double> &Ddq, MPI_Comm comm) {
  double s = 0.0;
  for (std::size_t i = 0; i < R_trial.size(); ++i) s += (R_trial[i] + omega * Ddq[i]) * (R_trial[i] + omega * Ddq[i]);
  MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_DOUBLE, MPI_SUM, comm);
  return std::sqrt(s);
}

const char *step_limit_name(StepLimit s) {
  switch (s) {
  case StepLimit::Full: return "full";
  case StepLimit::Positivity: return "positivity";
  case StepLimit::LineSearch: return "line search";
  case StepLimit::Rejected: return "rejected";
  }
  return "?";
}

void CflLaw::accepted(StepLimit limit, double omega, double r) {
  switch (limit) {
  case StepLimit::Full: {
    const double ser = cfl_ref_ * std::pow(r_ref_ / r, o_.exponent);
    double next = std::min({o_.max, o_.max_growth * cfl_, std::max(o_.growth * cfl_, ser)});
    if (cfl_fail_ > 0.0 && r < 0.1 * r_fail_) cfl_fail_ = 0.0; // far from where it failed: forget it
    if (cfl_fail_ > 0.0 && o_.fail_growth > 0.0) next = std::min(next, std::max(0.7 * cfl_fail_, o_.fail_growth * cfl_));
    cfl_ = std::max(cfl_, next);
    break;
  }
  case StepLimit::Positivity:
    // a guard that cut the step to a tenth: the pseudo-time step was too long
    if (omega < 0.1) restart(0.5 * cfl_, r);
    break;
  case StepLimit::LineSearch:
    failed(r);
    restart(std::max(o_.cut_floor, omega) * cfl_, r);
    break;
  case StepLimit::Rejected: rejected(r); break;
  }
}

} // namespace sdeu
