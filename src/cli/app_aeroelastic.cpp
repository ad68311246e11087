// The aeroelastic branch of `sdeu unsteady`: reads the typical section
// (-flutter_*), the speed index and the initial displacement, marches the
// coupled response and writes unsteady.json (= unsteady_aeroelastic.json)
// and unsteady_aeroelastic_history.csv.
#include "cli/app_aeroelastic.hpp"

#include <cmath>

#include "cli/app_common.hpp"
#include "cli/options.hpp"
#include "cli/reference_json.hpp"
#include "io/csv.hpp"

namespace sdeu {

PetscErrorCode read_aeroelastic_options(const UnsteadyOptions &u, AeroelasticOptions *o) {
  double pitch_deg = 0.0;
  PetscFunctionBeginUser;
  PetscCall(read_typical_section(&o->section));
  PetscCheck(opt::has("-unsteady_speed_index"), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "-unsteady_aeroelastic true needs -unsteady_speed_index V (U/(b omega_alpha sqrt(mu)))");
  PetscCall(opt::get_real("-unsteady_speed_index", &o->speed_index, 0.0, 1e3, true));
  PetscCall(opt::get_real("-unsteady_initial_pitch", &pitch_deg, -10.0, 10.0));
  PetscCall(opt::get_real("-unsteady_initial_plunge", &o->initial_plunge, -1.0, 1.0));
  PetscCall(opt::get_real("-unsteady_coupling_tol", &o->coupling_tol, 0.0, 1.0, true));
  PetscCall(opt::get_int("-unsteady_coupling_max_it", &o->coupling_max_it, 1, 1000));
  PetscCall(opt::get_bool("-unsteady_coupling_aitken", &o->coupling_aitken));
  PetscCall(opt::get_real("-unsteady_fit_start", &o->fit_start, 0.0, 1e4));
  o->initial_pitch = degrees_to_radians(pitch_deg);
  o->periods = u.periods;
  o->steps_per_period = u.steps_per_period;
  o->inner = InnerTolerance{u.inner_rtol, u.inner_atol, u.inner_max_it};
  o->reuse = u.reuse;
  o->deformation = u.deformation;
  o->quiet = u.quiet;
  PetscCall(guarded(PETSC_COMM_WORLD, [&] { check_aeroelastic_options(*o); }));
  PetscFunctionReturn(0);
}

namespace {

Json modes_json(const std::vector<DampedMode> &modes) {
  Json a = Json::array();
  for (const auto &m : modes) {
    Json j = Json::object();
    j["growth_rate"] = m.growth;
    j["frequency_ratio"] = m.frequency;
    j["amplitude"] = m.amplitude;
    j["end_amplitude"] = m.end_amplitude;
    if (m.frequency > 0.0) j["log_decrement"] = m.log_decrement();
    a.push(j);
  }
  return a;
}

// the oscillation that dominates the end of the record
const DampedMode *response_mode(const std::vector<DampedMode> &modes) {
  for (const auto &m : modes)
    if (m.frequency > 0.0) return &m;
  return nullptr;
}

} // namespace

PetscErrorCode run_aeroelastic(AppContext &ctx, Grid grid, const FlowSpec &flow, const AeroelasticOptions &o) {
  FlowProblem<2> p;
  std::vector<double> qbar;
  AeroelasticResult res;
  PetscFunctionBeginUser;
  PetscCall(guarded(ctx.comm, [&] { p = make_flow_problem<2>(std::move(grid), flow); }));
  PetscCall(read_matching_state(ctx, p.grid, flow, 2, p.conn.cells, &qbar));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm,
                          "sdeu unsteady (aeroelastic): %s, %zu cells, speed index %g (U_r %g), released at h/b %g, "
                          "alpha %g deg; %d periods x %d steps of 2 pi/omega_alpha\n",
                          ctx.case_name.c_str(), p.conn.cells, o.speed_index, o.speed_index * std::sqrt(o.section.mu),
                          o.initial_plunge, o.initial_pitch * 180.0 / M_PI, o.periods, o.steps_per_period));
  PetscCall(prepare_output(ctx));
  PetscCall(solve_aeroelastic(ctx.comm, p, qbar, o, &res, [&] { return check_options_used(ctx, "-unsteady_"); }));
  const TypicalSection &s = o.section;
  Json j = Json::object();
  j["case"] = ctx.case_name;
  j["mode"] = "aeroelastic";
  j["mach"] = flow.mach;
  j["alpha_deg"] = flow.alpha_deg;
  put_reference(j, p.ref, p.axes);
  Json js = Json::object();
  js["a"] = s.a, js["x_alpha"] = s.x_alpha, js["r_alpha2"] = s.r_alpha2;
  js["omega_ratio"] = s.omega_ratio, js["mu"] = s.mu, js["elastic_axis"] = s.pitch_axis();
  j["structure"] = js;
  j["speed_index"] = o.speed_index;
  j["reduced_speed"] = res.reduced_speed;
  j["omega_alpha"] = res.omega_alpha;
  j["k_alpha"] = res.omega_alpha * p.ref.chord / flow.mach;
  j["dt"] = res.dt;
  j["periods"] = o.periods;
  j["steps_per_period"] = o.steps_per_period;
  j["initial_pitch_deg"] = o.initial_pitch * 180.0 / M_PI;
  j["initial_plunge"] = o.initial_plunge;
  j["fit_start_periods"] = o.fit_start;
  // the response: the oscillation of α(t) that dominates the end of the record,
  // in the units of the p-k eigenvalue p = (σ + iω)/ω_α
  const DampedMode *m = response_mode(res.alpha_modes);
  Json r = Json::object();
  if (m) {
    r["growth_rate"] = m->growth;
    r["frequency_ratio"] = m->frequency;
    r["log_decrement"] = m->log_decrement();
    r["damping_g"] = 2.0 * m->growth / m->frequency; // p-k's g = 2 Re(p)/Im(p)
    r["growing"] = m->growth > 0.0;
  }
  j["response"] = r;
  j["alpha_modes"] = modes_json(res.alpha_modes);
  j["h_modes"] = modes_json(res.h_modes);
  j["CL_mean"] = res.CL_mean;
  j["CM_mean_elastic_axis"] = res.CM_mean;
  j["steps"] = res.steps;
  j["coupling_tol"] = o.coupling_tol;
  j["coupling_iterations"] = res.coupling_total;
  j["coupling_iterations_max"] = res.coupling_worst;
  j["coupling_contraction_max"] = res.worst_contraction;
  j["coupling_change_max"] = res.worst_coupling_change;
  j["uncoupled_steps"] = res.uncoupled_steps;
  j["newton_iterations"] = res.newton_iterations;
  j["linear_iterations"] = res.linear_iterations;
  j["unconverged_steps"] = res.unconverged_steps;
  j["inner_rtol"] = o.inner.rtol;
  j["worst_inner_excess"] = res.worst_inner_excess;
  j["wall_seconds"] = res.wall_seconds;
  j["conventions"] = "h/b down, alpha nose-up (rad in the fits), C_up and C_M (about the elastic axis) minus the "
                     "mean flow's; rates and frequencies per omega_alpha";
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < res.t.size(); ++k)
    rows.push_back({res.t[k], res.t[k] * res.omega_alpha, res.h[k], res.alpha[k] * 180.0 / M_PI, res.C_up[k],
                    res.C_M[k], res.CL[k], double(res.coupling_iterations[k])});
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  // the results are the same on every rank (solve_aeroelastic): rank 0 writes
  if (rank == 0) PetscCall(guarded(PETSC_COMM_SELF, [&] {
    write_csv(ctx.output_dir + "/unsteady_aeroelastic_history.csv",
              {"t", "tau", "h_over_b", "alpha_deg", "C_up", "C_M", "CL", "coupling_iterations"}, rows,
              "t in chord / a_inf, tau = omega_alpha t; h/b down; C_up, C_M (elastic axis) minus the mean flow's");
  }));
  PetscCall(write_json(ctx, "unsteady_aeroelastic.json", j));
  PetscCall(write_json(ctx, "unsteady.json", j));
  if (!ctx.quiet && m)
    PetscCall(PetscPrintf(ctx.comm,
                          "  response: Re p %.5f, omega/omega_alpha %.5f, log decrement %.4f (%s); coupling %d "
                          "iterations in %d steps (at most %d); %.1f s\n",
                          m->growth, m->frequency, m->log_decrement(), m->growth > 0 ? "grows" : "decays",
                          res.coupling_total, res.steps, res.coupling_worst, res.wall_seconds));
  PetscCheck(res.uncoupled_steps == 0, ctx.comm, PETSC_ERR_NOT_CONVERGED,
             "%d time steps did not reach -unsteady_coupling_tol %g within -unsteady_coupling_max_it %d (largest "
             "change %.2e); results written but not trustworthy",
             res.uncoupled_steps, o.coupling_tol, o.coupling_max_it, res.worst_coupling_change);
  PetscCheck(res.worst_inner_excess <= 100.0, ctx.comm, PETSC_ERR_NOT_CONVERGED,
             "%d time steps did not reach the inner tolerance %g, the worst %.3gx short of it; results written but "
             "not trustworthy",
             res.unconverged_steps, o.inner.rtol, res.worst_inner_excess);
  PetscCheck(m, ctx.comm, PETSC_ERR_NOT_CONVERGED, "no oscillation found in alpha(t) from period %g on",
             o.fit_start);
  PetscFunctionReturn(0);
}

} // namespace sdeu
