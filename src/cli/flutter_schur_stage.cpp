// The Schur stage of `sdeu flutter` (flutter_schur_stage.hpp).
#include "cli/flutter_schur_stage.hpp"

#include <cmath>

#include "cli/app_common.hpp"
#include "solvers/flutter_schur.hpp"
#include "solvers/lfd_laplace.hpp"

namespace sdeu {

namespace {

template <int D>
PetscErrorCode refine(AppContext &ctx, Grid grid, const FlowSpec &flow, const LfdOptions &o, const FlutterStructure &s,
                      FlutterMachResult *out) {
  FlowProblem<D> p;
  std::vector<double> qbar;
  LaplaceGaf<D> gaf;
  PetscFunctionBeginUser;
  PetscCall(guarded(ctx.comm, [&] { p = make_flow_problem<D>(std::move(grid), flow); }));
  PetscCall(read_matching_state(ctx, p.grid, flow, D, p.conn.cells, &qbar));
  PetscCall(gaf.setup(ctx.comm, p, qbar, o));
  PetscCheck(o.modes == s.lfd_modes, ctx.comm, PETSC_ERR_PLIB,
             "schur: %zu lfd modes for %zu structural DOFs, or in another order", o.modes.size(), s.lfd_modes.size());
  // PETSc errors inside the callback become exceptions, caught below
  SchurModel m;
  m.mass = s.mass, m.stiffness = s.stiffness, m.mu = s.mu;
  m.aero = [&](cplx kappa, Eigen::MatrixXcd *A, Eigen::MatrixXcd *dA) {
    Eigen::MatrixXcd Q, dQ;
    if (gaf.evaluate(kappa, &Q, dA ? &dQ : nullptr))
      throw std::runtime_error("schur: the lfd solve at kappa = " + std::to_string(kappa.real()) + " + " +
                               std::to_string(kappa.imag()) + "i failed");
    *A = s.aero(Q);
    if (dA) *dA = s.aero(dQ);
  };
  const double sq = std::sqrt(s.mu);
  for (FlutterPoint &f : out->result.flutter) {
    SchurRefinement r;
    r.start = f;
    const LaplaceGafStats before = gaf.stats();
    SchurFlutter sf;
    try {
      sf = schur_flutter_point(m, f.reduced_speed, cplx(0.0, f.frequency_ratio), SchurOptions{});
    } catch (const std::exception &e) { // the p-k point is kept, flagged in flutter.json
      r.converged = false;
      r.seconds = gaf.stats().seconds - before.seconds;
      out->schur.push_back(r);
      PetscCall(PetscPrintf(ctx.comm, "sdeu flutter: schur from p-k V_f = %.6f failed (%s); the p-k point is kept\n",
                            f.speed_index, e.what()));
      continue;
    }
    f.reduced_speed = sf.reduced_speed, f.speed_index = sf.reduced_speed / sq;
    f.frequency_ratio = sf.frequency_ratio, f.k_red = sf.k_red, f.extrapolated = false;
    r.speed_iterations = sf.speed_iterations, r.eigen_iterations = sf.eigen_iterations;
    r.aero_evaluations = gaf.stats().evaluations - before.evaluations;
    r.solves = gaf.stats().solves - before.solves;
    r.krylov_iterations = gaf.stats().iterations - before.iterations;
    r.preconditioners = gaf.stats().preconditioners - before.preconditioners;
    r.seconds = gaf.stats().seconds - before.seconds;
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

} // namespace

PetscErrorCode schur_flutter_stage(AppContext &ctx, const FlutterStructure &s, FlutterMachResult *out) {
  Grid grid;
  FlowSpec flow;
  LfdOptions o;
  PetscFunctionBeginUser;
  PetscCall(make_case_grid(ctx, &grid));
  PetscCall(read_flow_spec(&flow));
  PetscCall(read_lfd_options(&o, true));
  // the Newton iterates' s lie close together: keep the preconditioner across
  // them while it pays (the sweep policy's break-even rule), whatever the
  // case's -lfd_reuse says for a sweep over a k list
  o.solver.policy = ReusePolicy::Sweep;
  if (grid.dim == 2) PetscCall(refine<2>(ctx, std::move(grid), flow, o, s, out));
  else PetscCall(refine<3>(ctx, std::move(grid), flow, o, s, out));
  PetscFunctionReturn(0);
}

} // namespace sdeu
