// `sdeu unsteady`: the nonlinear time-domain reference at finite amplitude,
// marched from <output_dir>/steady.state (computed first when missing, as
// `sdeu lfd` does).
// Writes unsteady.json and unsteady_<mode>_k<k>.json (same content), and
// unsteady_<mode>_k<k>_history.csv with the load history.
#include <cmath>
#include <cstdio>

#include "cli/app_aeroelastic.hpp"
#include "cli/app_common.hpp"
#include "cli/options.hpp"
#include "cli/wing_sections.hpp"
#include "cli/reference_json.hpp"
#include "io/csv.hpp"
#include "solvers/unsteady_solver.hpp"

namespace sdeu {

namespace {

PetscErrorCode read_unsteady_options(UnsteadyOptions *o, double *amplitude_input, bool quiet) {
  std::string deformation = "blend";
  PetscFunctionBeginUser;
  PetscCall(opt::get_string("-unsteady_mode", &o->mode));
  PetscCall(opt::get_real("-unsteady_k_red", &o->k_red, 0.0, 50.0, true));
  PetscCall(opt::get_real("-unsteady_amplitude", amplitude_input, 0.0, 10.0, true));
  PetscCall(opt::get_int("-unsteady_periods", &o->periods, 1, 10000));
  PetscCall(opt::get_real("-unsteady_periodic_tol", &o->periodic_tol, 0.0, 1.0));
  PetscCall(opt::get_int("-unsteady_max_periods", &o->max_periods, 1, 10000));
  PetscCall(opt::get_int("-unsteady_steps_per_period", &o->steps_per_period, 4, 1000000));
  PetscCall(opt::get_real("-unsteady_inner_rtol", &o->inner_rtol, 0.0, 1.0));
  PetscCall(opt::get_int("-unsteady_inner_max_it", &o->inner_max_it, 1, 1000));
  PetscCall(opt::get_int("-unsteady_pc_lag", &o->reuse.pc_lag, 1, 1000000));
  std::string op = "exact";
  PetscCall(opt::get_choice("-unsteady_operator", {"exact", "lagged"}, &op));
  o->reuse.lagged_operator = op == "lagged";
  PetscCall(opt::get_int("-unsteady_harmonics", &o->harmonics, 1, 10));
  PetscCall(opt::get_real("-pitch_axis", &o->pitch_axis, -2.0, 3.0));
  PetscCall(opt::get_real("-flap_hinge", &o->flap_hinge, 0.0, 1.0));
  PetscCall(opt::get_choice("-lfd_deformation", {"blend", "rigid"}, &deformation));
  PetscCall(opt::get_real("-lfd_decay_radius", &o->deformation.decay_radius, 0.0, 1e6, true));
  o->deformation.kind = deformation == "rigid" ? Deformation::Rigid : Deformation::Blend;
  // degrees for the angular modes (pitch, flap), chords for plunge
  o->amplitude = o->mode == "plunge" || o->mode.rfind("file:", 0) == 0 ? *amplitude_input
                                                                         : degrees_to_radians(*amplitude_input);
  o->quiet = quiet;
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode run(AppContext &ctx, Grid grid, const FlowSpec &flow, const UnsteadyOptions &o, double amp_in,
                   const WingStations &stations) {
  FlowProblem<D> p;
  std::vector<double> qbar;
  UnsteadyResult res;
  PetscFunctionBeginUser;
  PetscCall(guarded(ctx.comm, [&] { p = make_flow_problem<D>(std::move(grid), flow); }));
  PetscCall(read_matching_state(ctx, p.grid, flow, D, p.conn.cells, &qbar));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm, "sdeu unsteady: %s, %zu cells, %s k_red %g amplitude %g, %d periods x %d steps\n",
                          ctx.case_name.c_str(), p.conn.cells, o.mode.c_str(), o.k_red, amp_in, o.periods,
                          o.steps_per_period));
  PetscCall(solve_unsteady<D>(ctx.comm, p, qbar, o, &res,
                              [&] { return check_options_used(ctx, "-unsteady_"); }));
  Json j = Json::object();
  j["case"] = ctx.case_name;
  j["mode"] = o.mode;
  j["k_red"] = o.k_red;
  j["amplitude"] = amp_in;
  j["amplitude_units"] = o.mode == "plunge" ? "c_ref" : "deg";
  j["mach"] = flow.mach;
  put_reference(j, p.ref, p.axes);
  j["alpha_deg"] = flow.alpha_deg;
  j["CL"] = Json::pair(res.CL1.real(), res.CL1.imag());
  j["CM"] = Json::pair(res.CM1.real(), res.CM1.imag());
  j["CL_mean"] = res.CL_mean;
  j["CM_mean"] = res.CM_mean;
  Json hl = Json::array(), hm = Json::array();
  for (std::size_t n = 0; n < res.CL_harmonics.size(); ++n) {
    hl.push(Json::pair(res.CL_harmonics[n].real(), res.CL_harmonics[n].imag()));
    hm.push(Json::pair(res.CM_harmonics[n].real(), res.CM_harmonics[n].imag()));
  }
  j["CL_harmonics"] = hl;
  j["CM_harmonics"] = hm;
  j["periods"] = res.periods;
  j["periodic_tol"] = o.periodic_tol;
  j["periodic"] = res.periodic;
  j["steps_per_period"] = o.steps_per_period;
  j["periodicity_error"] = res.periodicity_error;
  j["newton_iterations"] = res.newton_iterations;
  j["linear_iterations"] = res.linear_iterations;
  j["pc_setups"] = res.pc_setups;
  j["pc_lag"] = o.reuse.pc_lag;
  j["jacobian_assemblies"] = res.jacobian_assemblies;
  j["operator"] = o.reuse.lagged_operator ? "lagged" : "exact";
  j["unconverged_steps"] = res.unconverged_steps;
  j["inner_rtol"] = o.inner_rtol;
  j["worst_inner_ratio"] = res.worst_inner_ratio;
  j["worst_inner_excess"] = res.worst_inner_excess;
  j["wall_seconds"] = res.wall_seconds;
  j["conventions"] = "first harmonics per unit amplitude (per radian for pitch), as lfd.json";
  char tag[64];
  std::snprintf(tag, sizeof tag, "unsteady_%s_k%.4g", o.mode.c_str(), o.k_red);
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < res.t.size(); ++k) rows.push_back({res.t[k], res.a[k], res.CL[k], res.CD[k], res.CM[k]});
  // a wing: the time-domain c_p (mean, first harmonic) along the sections
  WingSurface wing;
  if (D == 3 && !stations.eta.empty())
    PetscCall(guarded(ctx.comm, [&] {
      const auto sp = surface_pressure<D, double>(p.conn, p.scheme, p.geom, p.X.data(), qbar.data(), p.axes.q_inf);
      wing = make_wing_surface(p.conn, p.X, sp, stations);
      if (wing.faces.size() != res.cp1.size())
        throw std::runtime_error("unsteady sections: the time-domain c_p is not on the mean grid's wall faces");
    }));
  PetscCall(prepare_output(ctx));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  // the results are the same on every rank (solve_unsteady): rank 0 writes
  if (rank == 0) PetscCall(guarded(PETSC_COMM_SELF, [&] {
    if (!wing.sections.empty())
      write_csv(ctx.output_dir + "/" + tag + "_sections.csv", section_cp_columns(true),
                section_cp_rows(wing, p.X, res.cp_mean, &res.cp1),
                "time domain, last period: mean and first harmonic of c_p along the spanwise sections");
    write_csv(ctx.output_dir + "/" + tag + "_history.csv", {"t", "a", "CL", "CD", "CM"}, rows,
              "time in chord / a_inf; a: mode amplitude (radians for pitch)");
    std::vector<std::vector<double>> cp_rows;
    for (std::size_t f = 0; f < res.cp1.size(); ++f)
      cp_rows.push_back({res.cp_x[f], res.cp_y[f], res.cp_mean[f], res.cp1[f].real(), res.cp1[f].imag()});
    write_csv(ctx.output_dir + "/" + tag + "_cp.csv", {"x", D == 2 ? "y" : "z", "cp_mean", "cp_re", "cp_im"}, cp_rows,
              "time domain, last period: mean and first harmonic of c_p per unit amplitude (lfd convention)");
  }));
  PetscCall(write_json(ctx, std::string(tag) + ".json", j));
  PetscCall(write_json(ctx, "unsteady.json", j));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm,
                          "  CL1 (%.5f, %.5f)  CM1 (%.5f, %.5f)  per unit amplitude; periodicity error %.2e; %.1f s\n",
                          res.CL1.real(), res.CL1.imag(), res.CM1.real(), res.CM1.imag(), res.periodicity_error,
                          res.wall_seconds));
  PetscCheck(res.periodic, ctx.comm, PETSC_ERR_NOT_CONVERGED,
             "no periodic state within -unsteady_max_periods %d: the first harmonics still change by %.2e over the "
             "last period (-unsteady_periodic_tol %g); results written with \"periodic\": false",
             res.periods, res.periodicity_error, o.periodic_tol);
  // a step that stopped within 100x its inner tolerance is reported, one
  // beyond that is an error: its time-step error is no longer the BDF2 one
  if (res.unconverged_steps > 0 && res.worst_inner_excess <= 100.0)
    PetscCall(PetscPrintf(ctx.comm,
                          "sdeu: warning: %d of %d time steps stopped short of the inner tolerance %g, at most %.1fx it "
                          "(\"unconverged_steps\" in unsteady.json)\n",
                          res.unconverged_steps, res.steps, o.inner_rtol, res.worst_inner_excess));
  PetscCheck(res.worst_inner_excess <= 100.0, ctx.comm, PETSC_ERR_NOT_CONVERGED,
             "%d time steps did not reach the inner tolerance %g, the worst %.3gx short of it (|R*|/|R*0| %.2e); "
             "results written but not trustworthy",
             res.unconverged_steps, o.inner_rtol, res.worst_inner_excess, res.worst_inner_ratio);
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode app_unsteady(AppContext &ctx) {
  PetscLogStage stage;
  Grid grid;
  FlowSpec flow;
  UnsteadyOptions o;
  WingStations stations; // -wing_stations
  double amp = 1.0;
  bool aeroelastic = false; // the typical section coupled: a free response (app_aeroelastic.hpp)
  PetscFunctionBeginUser;
  PetscCall(PetscLogStageRegister("TimeDomain", &stage));
  PetscCall(PetscLogStagePush(stage));
  PetscCall(make_case_grid(ctx, &grid));
  PetscCall(read_wing_stations(ctx.comm, grid.dim, &stations)); // before any solve: a bad station costs seconds
  PetscCall(read_flow_spec(&flow));
  PetscCall(read_unsteady_options(&o, &amp, ctx.quiet));
  PetscCall(opt::get_bool("-unsteady_aeroelastic", &aeroelastic));
  AeroelasticOptions ae;
  if (aeroelastic) {
    PetscCheck(grid.dim == 2, ctx.comm, PETSC_ERR_USER_INPUT,
               "-unsteady_aeroelastic: the typical section is a 2D model; the grid is %dD", grid.dim);
    PetscCall(read_aeroelastic_options(o, &ae));
  }
  PetscCall(ensure_steady_state(ctx));
  if (aeroelastic) PetscCall(run_aeroelastic(ctx, std::move(grid), flow, ae));
  else if (grid.dim == 2) PetscCall(run<2>(ctx, std::move(grid), flow, o, amp, stations));
  else PetscCall(run<3>(ctx, std::move(grid), flow, o, amp, stations));
  PetscCall(PetscLogStagePop());
  PetscCall(check_options_used(ctx, "-unsteady_", true));
  PetscFunctionReturn(0);
}

} // namespace sdeu
