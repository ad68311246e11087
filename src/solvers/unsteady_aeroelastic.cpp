// The coupled free response of unsteady_aeroelastic.hpp.
#include "solvers/unsteady_aeroelastic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "mesh/moving_grid.hpp"
#include "parallel/distributed_problem.hpp"
#include "parallel/wall_reductions.hpp"
#include "physics/loads.hpp"
#include "solvers/flutter_time_integration.hpp"

namespace sdeu {

void check_aeroelastic_options(const AeroelasticOptions &o) {
  auto bad = [](const std::string &what) { throw std::invalid_argument(what); };
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  if (o.section.g_h != 0.0 || o.section.g_alpha != 0.0)
    bad("-flutter_damping " + num(o.section.g_h) + "," + num(o.section.g_alpha) +
        ": hysteretic structural damping has no time-domain form; the aeroelastic time domain takes 0,0");
  if (!(o.speed_index > 0.0)) bad("-unsteady_speed_index must be > 0, got " + num(o.speed_index));
  if (o.initial_pitch == 0.0 && o.initial_plunge == 0.0)
    bad("-unsteady_initial_pitch and -unsteady_initial_plunge are both 0: nothing to release");
  if (!(o.fit_start < o.periods))
    bad("-unsteady_fit_start " + num(o.fit_start) + " must be below -unsteady_periods " + std::to_string(o.periods));
}

// On more than one rank the flow runs on this rank's part of p, as in
// solve_unsteady: the replicated grid moves whole on every rank, the loads
// are summed over the ranks, and every rank integrates the two structural
// DOFs with the same summed loads (an ODE of two unknowns: replicated, so the
// grid motion needs no broadcast).
PetscErrorCode solve_aeroelastic(MPI_Comm comm, const FlowProblem<2> &p_global, const std::vector<double> &qbar,
                                 const AeroelasticOptions &o, AeroelasticResult *res,
                                 const std::function<PetscErrorCode()> &after_setup) {
  constexpr int D = 2, NV = D + 2;
  const TypicalSection &s = o.section;
  DualTimeStepSolver<D> stepper;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  const double t_start = MPI_Wtime();
  PetscCallMPI(MPI_Comm_size(comm, &size));
  FlowProblem<D> part;
  const bool distributed = size > 1 && !p_global.halo;
  if (distributed) PetscCall(distribute_problem<D>(comm, p_global, &part));
  const FlowProblem<D> &p = distributed ? part : p_global; // the cells and faces this rank computes
  try {
    check_aeroelastic_options(o);
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", e.what());
  }
  // the plunge and pitch grid fields about the elastic axis
  const double axis = s.pitch_axis(); // x/c on c_ref from the leading edge
  std::vector<std::vector<double>> dX;
  try {
    DeformationOptions deformation = o.deformation;
    deformation.decay_radius *= p.ref.chord; // given in c_ref
    dX = grid_perturbations(p_global.conn, p.X, // of the whole grid's wall
                            {parse_mode("plunge", p.ref, axis, 0.75), parse_mode("pitch", p.ref, axis, 0.75)},
                            deformation);
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", e.what());
  }
  const double U = p.flow.mach, b = 0.5 * p.ref.chord;
  res->reduced_speed = o.speed_index * std::sqrt(s.mu);
  res->omega_alpha = U / (b * res->reduced_speed);
  const double dtau = 2.0 * M_PI / o.steps_per_period, dt = dtau / res->omega_alpha;
  res->dt = dt;
  auto grid_of = [&](const Eigen::Vector2d &x) {
    std::vector<double> X(p.X);
    const double xi = -0.5 * x(0); // plunge per c_ref up
    for (std::size_t i = 0; i < X.size(); ++i) X[i] += xi * dX[0][i] + x(1) * dX[1][i];
    return X;
  };
  // loads about the elastic axis, which moves with the plunge (the pitch
  // turns about it); C_up = C_L cos α∞ + C_D sin α∞, the upward force
  LoadAxes axes = p.axes;
  axes.moment_axis = p.ref.station(axis);
  const double up0 = axes.reference_up;
  auto loads_at = [&](const Eigen::Vector2d &x, const Geometry<double> &g, const std::vector<double> &X,
                      const std::vector<double> &q) {
    LoadAxes a = axes;
    a.reference_up = up0 - 0.5 * x(0) * p.ref.chord;
    return loads_over_ranks<D>(p, g, X.data(), q.data(), a);
  };
  std::vector<double> q = distributed ? part.halo->local_part(qbar) : qbar, q_old(q), q_new(q.size());
  const Loads<double> mean = loads_at(Eigen::Vector2d::Zero(), p.geom, p.X, q);
  const double ca = std::cos(axes.alpha), sa = std::sin(axes.alpha);
  const double Cup_mean = mean.CL * ca + mean.CD * sa;
  res->CL_mean = mean.CL;
  res->CM_mean = mean.CM;

  PetscCall(stepper.setup(comm, p, o.reuse));
  if (after_setup) PetscCall(after_setup());

  // released at rest: the structure displaced, the flow the mean flow carried
  // with the grid (cell values unchanged)
  SectionHistory hist;
  hist.x = Eigen::Vector2d(o.initial_plunge, o.initial_pitch);
  hist.x_old = hist.x;
  std::vector<double> X = grid_of(hist.x);
  Geometry<double> g0 = compute_geometry(p.conn, X.data());
  std::vector<double> V = g0.volume, V_old = g0.volume, dV_prev(p.conn.faces.size(), 0.0);
  auto record = [&](double t, const Eigen::Vector2d &x, const Loads<double> &L, int iterations) {
    res->t.push_back(t);
    res->h.push_back(x(0));
    res->alpha.push_back(x(1));
    res->C_up.push_back(L.CL * ca + L.CD * sa - Cup_mean);
    res->C_M.push_back(L.CM - mean.CM);
    res->CL.push_back(L.CL);
    res->coupling_iterations.push_back(iterations);
  };
  record(0.0, hist.x, loads_at(hist.x, g0, X, q), 0);
  double scale = hist.x.lpNorm<Eigen::Infinity>(); // > 0: checked
  // the loads at the last two levels, for the predictor
  Eigen::Vector2d f_n = section_forcing(s, res->reduced_speed, res->C_up[0], res->C_M[0]), f_old = f_n;
  if (!o.quiet)
    PetscCall(PetscPrintf(comm, "  %6s %9s %11s %11s %10s %10s %5s %5s %5s %9s %8s\n", "step", "t*w_a", "h/b",
                          "alpha_deg", "C_up", "C_M", "coup", "newt", "lin", "|dx|/|x|", "sec"));
  const int nsteps = o.periods * o.steps_per_period;
  for (int n = 0; n < nsteps; ++n) {
    const bool bdf2 = n > 0;
    const BdfCoefficients bdf = bdf_coefficients(bdf2, dt), bdf_tau = bdf_coefficients(bdf2, dtau);
    const std::vector<double> src = bdf_source(bdf, NV, V, V_old, q, q_old);
    // predictor: the structural step under the loads extrapolated in time
    // (error O(Δτ²) in f, damped by the structure's response to a load, so
    // far closer than extrapolating x itself)
    Eigen::Vector2d x_k = section_bdf_step(s, bdf_tau, hist, bdf2 ? Eigen::Vector2d(2.0 * f_n - f_old) : f_n);
    Eigen::Vector2d r_prev = Eigen::Vector2d::Zero(), f = f_n, x_flow = x_k; // x_flow: the grid's state
    double relax = 1.0;
    for (std::size_t i = 0; i < q.size(); ++i) q_new[i] = bdf2 ? 2.0 * q[i] - q_old[i] : q[i];
    double r_ref = -1.0, change = INFINITY, last_change = INFINITY, worst_excess = 0.0;
    int k = 0, newton = 0, lin = 0;
    std::vector<double> X_new, dV;
    Geometry<double> g;
    Loads<double> L{};
    for (; k < o.coupling_max_it; ++k) {
      x_flow = x_k;
      X_new = grid_of(x_k);
      g = step_geometry(p.conn, bdf2, dt, X, X_new, dV_prev, &dV);
      DualStepStats st;
      PetscCall(stepper.solve(g, bdf.c_new, src, o.inner, r_ref, n + 1, &q_new, &st));
      if (r_ref < 0.0) r_ref = st.r0;
      newton += st.newton, lin += st.linear;
      worst_excess = st.excess(o.inner.rtol, r_ref);
      L = loads_at(x_k, g, X_new, q_new);
      f = section_forcing(s, res->reduced_speed, L.CL * ca + L.CD * sa - Cup_mean, L.CM - mean.CM);
      const Eigen::Vector2d x_next = section_bdf_step(s, bdf_tau, hist, f), r_k = x_next - x_k;
      change = r_k.lpNorm<Eigen::Infinity>() / std::max(scale, x_next.lpNorm<Eigen::Infinity>());
      if (k > 0 && last_change > 0.0) res->worst_contraction = std::max(res->worst_contraction, change / last_change);
      last_change = change;
      if (change <= o.coupling_tol) break;
      // Aitken's dynamic relaxation (Irons & Tuck 1969; Küttler & Wall,
      // Comput. Mech. 43, 2008): the secant estimate of the map's contraction
      // along the last two residuals
      if (k > 0 && o.coupling_aitken) {
        const Eigen::Vector2d dr = r_k - r_prev;
        if (dr.squaredNorm() > 0.0) relax = -relax * r_prev.dot(dr) / dr.squaredNorm();
      }
      r_prev = r_k;
      x_k += relax * r_k;
    }
    const int iterations = std::min(k + 1, o.coupling_max_it);
    if (change > o.coupling_tol) res->uncoupled_steps++;
    if (worst_excess > 1.0) res->unconverged_steps++;
    res->worst_inner_excess = std::max(res->worst_inner_excess, worst_excess);
    res->worst_coupling_change = std::max(res->worst_coupling_change, change);
    res->coupling_total += iterations;
    res->coupling_worst = std::max(res->coupling_worst, iterations);
    res->newton_iterations += newton;
    res->linear_iterations += lin;
    // the step's state is the one the flow was solved on (also when the
    // fixed point stopped short: the grid, flow and loads stay consistent)
    section_advance(&hist, x_flow, section_bdf_velocity(bdf_tau, hist, x_flow));
    f_old = f_n, f_n = f;
    scale = std::max(scale, x_flow.lpNorm<Eigen::Infinity>());
    q_old.swap(q);
    q.swap(q_new);
    X.swap(X_new);
    V_old.swap(V);
    V = g.volume;
    dV_prev = dV;
    record((n + 1) * dt, hist.x, L, iterations);
    if (!o.quiet && ((n + 1) % std::max(1, o.steps_per_period / 4) == 0 || n + 1 == nsteps))
      PetscCall(PetscPrintf(comm, "  %6d %9.4f %11.4e %11.4e %10.3e %10.3e %5d %5d %5d %9.1e %8.2f\n", n + 1,
                            (n + 1) * dtau, hist.x(0), hist.x(1) * 180.0 / M_PI, res->C_up.back(), res->C_M.back(),
                            iterations, newton, lin, change, MPI_Wtime() - t_start));
  }
  res->steps = nsteps;
  // the fits, in the structural time τ = ω_α t (growth = Re p, frequency = Im p)
  const std::size_t samples = res->t.size(), wanted = std::size_t(o.fit_start * o.steps_per_period);
  const std::size_t first = samples > wanted + 8 ? wanted : (samples > 8 ? samples - 8 : 0);
  try {
    res->alpha_modes = fit_damped_modes(std::vector<double>(res->alpha.begin() + first, res->alpha.end()), dtau);
    res->h_modes = fit_damped_modes(std::vector<double>(res->h.begin() + first, res->h.end()), dtau);
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", e.what());
  }
  res->wall_seconds = MPI_Wtime() - t_start;
  PetscCall(stepper.destroy());
  PetscFunctionReturn(0);
}

} // namespace sdeu
