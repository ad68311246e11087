#include "solvers/unsteady_solver.hpp"

#include <cmath>

#include "mesh/moving_grid.hpp"
#include "parallel/distributed_problem.hpp"
#include "parallel/wall_reductions.hpp"
#include "physics/surface.hpp"
#include "solvers/unsteady_dual_step.hpp"

namespace sdeu {

std::complex<double> fourier_coefficient(const std::vector<double> &t, const std::vector<double> &f, std::size_t first,
                                         std::size_t last, double omega, int n) {
  std::complex<double> c = 0.0;
  for (std::size_t k = first; k < last; ++k) c += f[k] * std::exp(std::complex<double>(0.0, -n * omega * t[k]));
  return c * (n == 0 ? 1.0 : 2.0) / double(last - first);
}

// On more than one rank the time steps run on this rank's part of p
// (parallel/distributed_problem.hpp): p and qbar are the global ones on every
// rank; the grid, replicated, moves whole on every rank (the node
// displacements are O(nodes)), the metrics, swept volumes and the inner
// solve are the rank's faces and cells, the loads are summed over the ranks
// and the surface pressure gathered at the end: res is the same on every rank.
template <int D>
PetscErrorCode solve_unsteady(MPI_Comm comm, const FlowProblem<D> &p_global, const std::vector<double> &qbar,
                              const UnsteadyOptions &o, UnsteadyResult *res,
                              const std::function<PetscErrorCode()> &after_setup) {
  constexpr int NV = D + 2;
  DualTimeStepSolver<D> stepper;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  const double t_start = MPI_Wtime();
  PetscCallMPI(MPI_Comm_size(comm, &size));
  FlowProblem<D> part;
  const bool distributed = size > 1 && !p_global.halo;
  if (distributed) PetscCall(distribute_problem<D>(comm, p_global, &part));
  const FlowProblem<D> &p = distributed ? part : p_global; // the cells and faces this rank computes
  MotionMode mode;
  std::vector<double> dX;
  try {
    mode = parse_mode(o.mode, p.ref, o.pitch_axis, o.flap_hinge);
    DeformationOptions deformation = o.deformation;
    deformation.decay_radius *= p.ref.chord; // given in c_ref
    dX = grid_perturbation(p_global.conn, p.X, mode, deformation); // of the whole grid's wall
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", e.what());
  }
  const double omega = p.ref.omega(o.k_red, p.flow.mach); // k = ω c_ref/U∞
  PetscCheck(omega > 0.0, comm, PETSC_ERR_USER_INPUT, "-unsteady_k_red must be positive, got %g", o.k_red);
  const double period = 2.0 * M_PI / omega, dt = period / o.steps_per_period;
  auto grid_at = [&](int n) {
    std::vector<double> X(p.X);
    const double a = o.amplitude * std::sin(omega * n * dt);
    for (std::size_t i = 0; i < X.size(); ++i) X[i] += a * dX[i];
    return X;
  };
  double ref[3] = {p.axes.moment_axis, 0.0, 0.0}, dref[3] = {0.0, 0.0, 0.0};
  ref[up_axis<D>()] = p.axes.reference_up;
  if (mode.kind != ModeKind::File) mode_displacement(mode, D, ref, dref); // as in lfd_solver.cpp

  PetscCall(stepper.setup(comm, p, o.reuse));
  if (after_setup) PetscCall(after_setup());

  std::vector<double> q = distributed ? part.halo->local_part(qbar) : qbar, q_old(q), q_new(q.size());
  std::vector<double> X_old = p.X, X = p.X, V_old = p.geom.volume, V = p.geom.volume;
  std::vector<double> dV_prev(p.conn.faces.size(), 0.0);
  // Fixed number of periods, or (periodic_tol > 0) at least o.periods and then
  // period by period until the first harmonics of c_L and c_M change by at most
  // periodic_tol over the last period (the start-up transient has decayed).
  const int P = o.steps_per_period;
  const int max_periods = o.periodic_tol > 0.0 ? std::max(o.periods, o.max_periods) : o.periods;
  int nsteps = o.periods * P; // the current plan; grows while not periodic
  std::vector<std::size_t> cp_faces; // the (local) wall faces of the c_p arrays
  auto record = [&](double t, const std::vector<double> &Xn, const std::vector<double> &qn, const Geometry<double> &g) {
    // body-fixed moment reference: the reference point moves with the body
    const double a = o.amplitude * std::sin(omega * t);
    LoadAxes axes = p.axes;
    axes.moment_axis += a * dref[0];
    axes.reference_up += a * dref[up_axis<D>()];
    const Loads<double> L = loads_over_ranks<D>(p, g, Xn.data(), qn.data(), axes);
    res->t.push_back(t);
    res->a.push_back(a);
    res->CL.push_back(L.CL);
    res->CD.push_back(L.CD);
    res->CM.push_back(L.CM);
    // surface pressure in the last period of the plan, accumulated into its
    // Fourier coefficients (a plan extended by one period starts afresh)
    const int step = int(res->t.size()) - 1;
    if (step > nsteps - P) {
      const auto sp = surface_pressure<D, double>(p.conn, p.scheme, g, p.X.data(), qn.data(), p.axes.q_inf);
      if (res->cp_x.empty())
        for (const auto &pt : sp)
          res->cp_x.push_back(pt.x), res->cp_y.push_back(D == 2 ? pt.y : pt.z), cp_faces.push_back(pt.face);
      if (step == nsteps - P + 1) { // the period starts
        res->cp1.assign(sp.size(), 0.0);
        res->cp_mean.assign(sp.size(), 0.0);
      }
      const std::complex<double> e = std::exp(std::complex<double>(0.0, -omega * t));
      for (std::size_t f = 0; f < sp.size(); ++f) {
        res->cp1[f] += sp[f].cp * e * (2.0 / o.steps_per_period);
        res->cp_mean[f] += sp[f].cp / o.steps_per_period;
      }
    }
  };
  record(0.0, X, q, p.geom);
  if (!o.quiet)
    PetscCall(PetscPrintf(comm, "  %6s %9s %10s %10s %10s %5s %5s %10s %8s %8s\n", "step", "t", "a(t)", "CL", "CM",
                          "newt", "lin", "|R*|/|R*0|", "sec", "left"));
  const std::complex<double> motion(0.0, -o.amplitude); // a(t) = A sin ωt = Re(−iA e^{iωt})
  // change of the first harmonics of c_L and c_M from the period ending at
  // sample N − P to the one ending at N (relative)
  auto period_change = [&]() {
    const std::size_t N = res->t.size();
    if (N < 2 * std::size_t(P) + 1) return double(NAN);
    double worst = 0.0;
    for (const std::vector<double> *f : {&res->CL, &res->CM}) {
      const auto now = fourier_coefficient(res->t, *f, N - P, N, omega, 1) / motion;
      const auto before = fourier_coefficient(res->t, *f, N - 2 * P, N - P, omega, 1) / motion;
      worst = std::max(worst, std::abs(now - before) / std::max(1e-300, std::abs(now)));
    }
    return worst;
  };
  for (int n = 0; n < nsteps; ++n) {
    const bool bdf2 = n > 0;
    const std::vector<double> X_new = grid_at(n + 1);
    std::vector<double> dV;
    const Geometry<double> g = step_geometry(p.conn, bdf2, dt, X, X_new, dV_prev, &dV);
    const std::vector<double> &V_new = g.volume;
    // R*(q) = c_new V_new q + src + R(q), src = −(c_n V q^n) + c_o V_old q^{n−1}
    const BdfCoefficients bdf = bdf_coefficients(bdf2, dt);
    const InnerTolerance inner{o.inner_rtol, o.inner_atol, o.inner_max_it};
    const std::vector<double> src = bdf_source(bdf, NV, V, V_old, q, q_old);
    // predictor: linear extrapolation in time
    for (std::size_t i = 0; i < q.size(); ++i) q_new[i] = bdf2 ? 2.0 * q[i] - q_old[i] : q[i];
    DualStepStats st;
    PetscCall(stepper.solve(g, bdf.c_new, src, inner, -1.0, n + 1, &q_new, &st));
    const int newton = st.newton, lin = st.linear;
    const double r0 = st.r0, r = st.r;
    // how far from its tolerance the step ended (≤ 1: converged)
    const double excess = st.excess(o.inner_rtol, r0);
    if (excess > 1.0) {
      res->unconverged_steps++;
      if (!o.quiet)
        PetscCall(PetscPrintf(comm,
                              "  warning: time step %d: the inner Newton stopped at |R*|/|R*0| = %.2e after %d "
                              "iterations, %.1fx its tolerance (-unsteady_inner_rtol %g, -unsteady_inner_max_it %d)\n",
                              n + 1, r / r0, newton, excess, o.inner_rtol, o.inner_max_it));
    }
    res->worst_inner_excess = std::max(res->worst_inner_excess, excess);
    res->worst_inner_ratio = std::max(res->worst_inner_ratio, r0 > 0 ? r / r0 : 0.0);
    res->newton_iterations += newton;
    res->linear_iterations += lin;
    q_old.swap(q);
    q.swap(q_new);
    X_old.swap(X);
    X = X_new;
    V_old.swap(V);
    V = V_new;
    dV_prev = dV;
    record((n + 1) * dt, X, q, g);
    if (!o.quiet && ((n + 1) % std::max(1, o.steps_per_period / 8) == 0 || n + 1 == nsteps))
      PetscCall(PetscPrintf(comm, "  %6d %9.4f %10.3e %10.6f %10.6f %5d %5d %10.2e %8.2f %7.0fs\n", n + 1,
                            (n + 1) * dt, res->a.back(), res->CL.back(), res->CM.back(), newton, lin,
                            r0 > 0 ? r / r0 : 0.0, MPI_Wtime() - t_start,
                            (MPI_Wtime() - t_start) / (n + 1) * (nsteps - n - 1))); // estimated time left
    // at the end of the plan: one more period while the harmonics still change
    if (n + 1 == nsteps && o.periodic_tol > 0.0 && nsteps < max_periods * P) {
      const double change = period_change();
      if (!(change <= o.periodic_tol)) {
        nsteps += P;
        if (!o.quiet)
          PetscCall(PetscPrintf(comm, "  first harmonics changed by %.2e over period %d (tolerance %.1e): one more period\n",
                                change, (n + 1) / P, o.periodic_tol));
      }
    }
  }
  res->steps = nsteps;
  res->periods = nsteps / P;

  // Fourier analysis of the last period (samples t_k, k = N−P+1..N) and the one before.
  const std::size_t N = res->t.size();
  auto transfer = [&](const std::vector<double> &f, std::size_t first, int n) {
    return fourier_coefficient(res->t, f, first, first + P, omega, n) / std::pow(motion, n);
  };
  for (auto &c : res->cp1) c /= motion; // per unit amplitude, lfd convention
  if (distributed) { // every rank's wall faces, in the global face order
    std::vector<double> rows;
    for (std::size_t f = 0; f < cp_faces.size(); ++f)
      rows.insert(rows.end(), {res->cp_x[f], res->cp_y[f], res->cp_mean[f], res->cp1[f].real(), res->cp1[f].imag()});
    PetscCall(gather_face_rows(part.halo.get(), cp_faces, 5, &rows));
    const std::size_t n = rows.size() / 5;
    res->cp_x.resize(n), res->cp_y.resize(n), res->cp_mean.resize(n), res->cp1.resize(n);
    for (std::size_t f = 0; f < n; ++f) {
      res->cp_x[f] = rows[5 * f], res->cp_y[f] = rows[5 * f + 1], res->cp_mean[f] = rows[5 * f + 2];
      res->cp1[f] = {rows[5 * f + 3], rows[5 * f + 4]};
    }
  }
  res->CL1 = transfer(res->CL, N - P, 1);
  res->CM1 = transfer(res->CM, N - P, 1);
  res->CL_mean = fourier_coefficient(res->t, res->CL, N - P, N, omega, 0).real();
  res->CM_mean = fourier_coefficient(res->t, res->CM, N - P, N, omega, 0).real();
  for (int h = 1; h <= o.harmonics; ++h) {
    res->CL_harmonics.push_back(transfer(res->CL, N - P, h));
    res->CM_harmonics.push_back(transfer(res->CM, N - P, h));
  }
  res->periodicity_error = period_change();
  res->periodic = !(o.periodic_tol > 0.0) || res->periodicity_error <= o.periodic_tol;
  res->wall_seconds = MPI_Wtime() - t_start;
  res->pc_setups = stepper.pc_setups();
  res->jacobian_assemblies = stepper.jacobian_assemblies();
  PetscCall(stepper.destroy());
  PetscFunctionReturn(0);
}

template PetscErrorCode solve_unsteady<2>(MPI_Comm, const FlowProblem<2> &, const std::vector<double> &,
                                          const UnsteadyOptions &, UnsteadyResult *,
                                          const std::function<PetscErrorCode()> &);
template PetscErrorCode solve_unsteady<3>(MPI_Comm, const FlowProblem<3> &, const std::vector<double> &,
                                          const UnsteadyOptions &, UnsteadyResult *,
                                          const std::function<PetscErrorCode()> &);

} // namespace sdeu
