// The in-process lfd stage and the Schur stage of `sdeu flutter`
// (flutter_schur_stage.hpp).
#include "cli/flutter_schur_stage.hpp"

#include <algorithm>
#include <cmath>

#include "cli/app_common.hpp"
#include "solvers/flutter_schur.hpp"
#include "solvers/lfd_laplace.hpp"

namespace sdeu {

namespace {

template <int D> class FlowStageOf : public FlowStage {
public:
  PetscErrorCode setup(AppContext &ctx, Grid grid, const FlowSpec &flow, const LfdOptions &o,
                       const FlutterStructure &s) {
    PetscFunctionBeginUser;
    PetscCheck(o.modes == s.lfd_modes, ctx.comm, PETSC_ERR_PLIB,
               "flutter: %zu lfd modes for %zu structural DOFs, or in another order", o.modes.size(),
               s.lfd_modes.size());
    PetscCall(guarded(ctx.comm, [&] { p_ = make_flow_problem<D>(std::move(grid), flow); }));
    PetscCall(read_matching_state(ctx, p_.grid, flow, D, p_.conn.cells, &qbar_));
    PetscCall(gaf_.setup(ctx.comm, p_, qbar_, o));
    PetscFunctionReturn(0);
  }
  PetscErrorCode gaf(std::complex<double> kappa, Eigen::MatrixXcd *Q, Eigen::MatrixXcd *dQ) override {
    return gaf_.evaluate(kappa, Q, dQ);
  }
  int evaluations() const override { return gaf_.stats().evaluations; }
  int solves() const override { return gaf_.stats().solves; }
  int krylov_iterations() const override { return gaf_.stats().iterations; }
  int preconditioners() const override { return gaf_.stats().preconditioners; }
  double seconds() const override { return gaf_.stats().seconds; }

private:
  FlowProblem<D> p_;
  std::vector<double> qbar_;
  LaplaceGaf<D> gaf_;
};

} // namespace

PetscErrorCode FlowStage::create(AppContext &ctx, const FlutterStructure &s, std::unique_ptr<FlowStage> *out) {
  Grid grid;
  FlowSpec flow;
  LfdOptions o;
  PetscFunctionBeginUser;
  PetscCall(make_case_grid(ctx, &grid));
  PetscCall(read_flow_spec(&flow));
  PetscCall(read_lfd_options(&o, true));
  // the κ of the refinement passes and of the Newton iterates lie close
  // together: keep the preconditioner while it pays (the sweep policy's
  // break-even rule), whatever the case's -lfd_reuse says for a k list
  o.solver.policy = ReusePolicy::Sweep;
  if (grid.dim == 2) {
    auto st = std::make_unique<FlowStageOf<2>>();
    PetscCall(st->setup(ctx, std::move(grid), flow, o, s));
    *out = std::move(st);
  } else {
    auto st = std::make_unique<FlowStageOf<3>>();
    PetscCall(st->setup(ctx, std::move(grid), flow, o, s));
    *out = std::move(st);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode schur_flutter_stage(AppContext &ctx, const FlutterStructure &s, FlowStage &flow, FlutterMachResult *out) {
  PetscFunctionBeginUser;
  // PETSc errors inside the callback become exceptions, caught below
  SchurModel m;
  m.mass = s.mass, m.stiffness = s.stiffness, m.mu = s.mu;
  m.aero = [&](cplx kappa, Eigen::MatrixXcd *A, Eigen::MatrixXcd *dA) {
    Eigen::MatrixXcd Q, dQ;
    if (flow.gaf(kappa, &Q, dA ? &dQ : nullptr))
      throw std::runtime_error("schur: the lfd solve at kappa = " + std::to_string(kappa.real()) + " + " +
                               std::to_string(kappa.imag()) + "i failed");
    *A = s.aero(Q);
    if (dA) *dA = s.aero(dQ);
  };
  const double sq = std::sqrt(s.mu);
  for (FlutterPoint &f : out->result.flutter) {
    SchurRefinement r;
    r.start = f;
    const int e0 = flow.evaluations(), s0 = flow.solves(), i0 = flow.krylov_iterations(), p0 = flow.preconditioners();
    const double t0 = flow.seconds();
    SchurFlutter sf;
    try {
      sf = schur_flutter_point(m, f.reduced_speed, cplx(0.0, f.frequency_ratio), SchurOptions{});
    } catch (const std::exception &e) { // the p-k point is kept, flagged in flutter.json
      r.converged = false;
      r.seconds = flow.seconds() - t0;
      out->schur.push_back(r);
      PetscCall(PetscPrintf(ctx.comm, "sdeu flutter: schur from p-k V_f = %.6f failed (%s); the p-k point is kept\n",
                            f.speed_index, e.what()));
      continue;
    }
    f.reduced_speed = sf.reduced_speed, f.speed_index = sf.reduced_speed / sq;
    f.frequency_ratio = sf.frequency_ratio, f.k_red = sf.k_red, f.extrapolated = false;
    r.speed_iterations = sf.speed_iterations, r.eigen_iterations = sf.eigen_iterations;
    r.aero_evaluations = flow.evaluations() - e0;
    r.solves = flow.solves() - s0;
    r.krylov_iterations = flow.krylov_iterations() - i0;
    r.preconditioners = flow.preconditioners() - p0;
    r.seconds = flow.seconds() - t0;
    if (!ctx.quiet)
      PetscCall(PetscPrintf(ctx.comm,
                            "sdeu flutter: schur from p-k V_f = %.6f, w_f = %.6f: V_f = %.6f, w_f = %.6f, k_f = %.5f "
                            "(%d speed and %d eigenvalue iterations, %d lfd evaluations, %d Krylov its, %d PCs, %.2f s)\n",
                            r.start.speed_index, r.start.frequency_ratio, f.speed_index, f.frequency_ratio, f.k_red,
                            r.speed_iterations, r.eigen_iterations, r.aero_evaluations, r.krylov_iterations,
                            r.preconditioners, r.seconds));
    out->schur.push_back(r);
  }
  std::sort(out->result.flutter.begin(), out->result.flutter.end(),
            [](const auto &x, const auto &y) { return x.speed_index < y.speed_index; });
  PetscFunctionReturn(0);
}

} // namespace sdeu
