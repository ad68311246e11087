// `sdeu steady`: the mean flow. Writes steady.json (loads, convergence,
// timing), steady_cp.csv (surface pressure), steady.state (read by lfd and
// unsteady, and by -steady_restart), steady_history.csv, and VTK and CGNS
// (steady.cgns, converged solves only) for ParaView.
// An unconverged solve still writes its files, marked "converged": false,
// and exits non-zero.
#include <cmath>

#include "cli/app_common.hpp"
#include "cli/options.hpp"
#include "cli/wing_sections.hpp"
#include "io/cgns_fields.hpp"
#include "cli/reference_json.hpp"
#include "io/csv.hpp"
#include "io/state_file.hpp"
#include "io/vtk.hpp"
#include "physics/surface.hpp"
#include "solvers/steady_solver.hpp"

namespace sdeu {

namespace {

PetscErrorCode read_steady_options(SteadyOptions *o, bool quiet) {
  std::string jac = !o->first_order_pc ? "exact" : o->face_state_pc ? "face_states" : "first_order";
  PetscFunctionBeginUser;
  PetscCall(opt::get_int("-steady_max_it", &o->max_it, 0, 100000));
  PetscCall(opt::get_real("-steady_rtol", &o->rtol, 0.0, 1.0));
  PetscCall(opt::get_real("-steady_atol", &o->atol, 0.0, 1e10));
  PetscCall(opt::get_real("-steady_cfl_initial", &o->cfl.initial, 0.0, 1e20, true));
  PetscCall(opt::get_real("-steady_freestream_cfl_initial", &o->freestream_cfl_initial, 0.0, 1e20, true));
  PetscCall(opt::get_real("-steady_cfl_max", &o->cfl.max, 0.0, 1e300, true));
  PetscCall(opt::get_real("-steady_cfl_exponent", &o->cfl.exponent, 0.0, 10.0));
  PetscCall(opt::get_real("-steady_cfl_growth", &o->cfl.growth, 1.0, 1e3));
  PetscCall(opt::get_real("-steady_cfl_cut_floor", &o->cfl.cut_floor, 1e-3, 1.0));
  PetscCall(opt::get_real("-steady_cfl_fail_growth", &o->cfl.fail_growth, 0.0, 1e3));
  PetscCall(opt::get_bool("-steady_merit_steady", &o->steady_merit));
  PetscCall(opt::get_choice("-steady_jacobian", {"exact", "first_order", "face_states"}, &jac));
  o->first_order_pc = jac != "exact";
  o->face_state_pc = jac == "face_states";
  PetscCall(opt::get_bool("-steady_monitor_detail", &o->monitor_detail));
  PetscCall(opt::get_real("-steady_limiter_smoothing", &o->smoothing, 0.0, 100.0));
  PetscCall(opt::get_int("-steady_smoothing_trigger", &o->smoothing_trigger, 0, 100000));
  PetscCall(opt::get_real("-steady_smoothing_rtol", &o->smoothing_rtol, 0.0, 1.0));
  PetscCall(opt::get_int("-steady_stall_window", &o->stall_window, 0, 100000));
  PetscCall(opt::get_int("-steady_grid_sequencing", &o->sequence_levels, 0, 10));
  PetscCall(opt::get_real("-steady_sequence_rtol", &o->sequence_rtol, 0.0, 1.0));
  PetscCall(opt::get_int("-steady_sequence_max_it", &o->sequence_max_it, 0, 100000));
  // a restart is already on this grid: no coarse start
  if (opt::has("-steady_restart")) o->sequence_levels = 0, o->from_freestream = false;
  o->quiet = quiet;
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode initial_state(const AppContext &ctx, const FlowProblem<D> &p, std::vector<double> *q) {
  std::string restart;
  PetscFunctionBeginUser;
  PetscCall(opt::get_string("-steady_restart", &restart));
  if (restart.empty()) {
    *q = uniform_state<D>(p.conn, p.scheme.q_inf);
    PetscFunctionReturn(0);
  }
  StateHeader h;
  PetscCall(guarded(ctx.comm, [&] { *q = read_state(restart, &h); }));
  PetscCheck(h.grid_signature == grid_signature(p.grid) && h.dim == D, ctx.comm, PETSC_ERR_USER_INPUT,
             "restart file %s belongs to another grid", restart.c_str());
  PetscFunctionReturn(0);
}

template <int D> Json history_json(const SteadyResult &r) {
  Json h = Json::array();
  for (const auto &it : r.history) {
    Json j = Json::object();
    j["iteration"] = it.iteration;
    j["residual"] = it.residual;
    j["cfl"] = it.cfl;
    j["linear_iterations"] = it.linear_iterations;
    j["relaxation"] = it.relaxation;
    j["seconds"] = it.seconds;
    h.push(j);
  }
  return h;
}

// Mean-flow fields for VTK: density, velocity, pressure, Mach, c_p.
template <int D> std::vector<CellField> flow_fields(const FlowProblem<D> &p, const std::vector<double> &q) {
  CellField rho{"density", 1, {}}, vel{"velocity", 3, {}}, pr{"pressure", 1, {}}, mach{"mach", 1, {}}, cp{"cp", 1, {}};
  const double p_inf = pressure<D>(p.scheme.q_inf, p.scheme.gas);
  for (std::size_t c = 0; c < p.conn.cells; ++c) {
    const auto w = to_primitive<D>(load_state<D>(q.data(), int(c)), p.scheme.gas);
    rho.values.push_back(w.rho);
    double u2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double u = d < D ? w.u[d] : 0.0;
      vel.values.push_back(u);
      u2 += u * u;
    }
    pr.values.push_back(w.p);
    mach.values.push_back(std::sqrt(u2) / sound_speed<D>(w, p.scheme.gas));
    cp.values.push_back((w.p - p_inf) / p.axes.q_inf);
  }
  return {rho, vel, pr, mach, cp};
}

template <int D>
PetscErrorCode run(AppContext &ctx, Grid grid, const FlowSpec &flow, const SteadyOptions &so, bool vtk_output,
                   bool cgns_output, const WingStations &stations) {
  FlowProblem<D> p;
  PetscMPIInt rank;
  std::vector<double> q;
  SteadyResult res;
  PetscFunctionBeginUser;
  PetscCall(guarded(ctx.comm, [&] { p = make_flow_problem<D>(std::move(grid), flow); }));
  PetscCall(initial_state<D>(ctx, p, &q));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm, "sdeu steady: %s, %zu cells, Mach %g, alpha %g deg\n", ctx.case_name.c_str(),
                          p.conn.cells, flow.mach, flow.alpha_deg));
  // a wing: the sections cut before the solve (a station that cuts nothing costs no solve)
  WingSurface wing;
  if (D == 3)
    PetscCall(guarded(ctx.comm, [&] {
      wing = make_wing_surface(p.conn, p.X, surface_pressure<D, double>(p.conn, p.scheme, p.geom, p.X.data(), q.data(),
                                                                         p.axes.q_inf), stations);
    }));
  PetscCall(solve_steady<D>(ctx.comm, p, so, q, &res, [&] { return check_options_used(ctx, "-steady_"); }));

  // PETSc's finite-difference check of the Jacobian, at the final (shocked, limited) state
  if (opt::has("-steady_snes_test_jacobian")) PetscCall(test_steady_jacobian<D>(ctx.comm, p, q));
  const Loads<double> L = integrate_loads<D, double>(p.conn, p.scheme, p.geom, p.X.data(), q.data(), p.axes);
  Json j = Json::object();
  j["case"] = ctx.case_name;
  j["converged"] = res.converged;
  j["reason"] = res.reason;
  j["mach"] = flow.mach;
  j["alpha_deg"] = flow.alpha_deg;
  j["moment_axis"] = flow.moment_axis;
  put_reference(j, p.ref, p.axes);
  j["CL"] = L.CL;
  j["CD"] = L.CD;
  j["CM"] = L.CM;
  j["nonlinear_iterations"] = res.iterations;
  j["linear_iterations"] = res.linear_iterations;
  j["residual_initial"] = res.r0;
  j["residual_final"] = res.r;
  j["residual_ratio"] = res.r / res.r0;
  j["residual_round_off_floor"] = res.round_off_floor;
  j["cells"] = (unsigned long)p.conn.cells;
  j["unknowns"] = (unsigned long)p.unknowns();
  j["wall_seconds"] = res.wall_seconds;
  Json t = Json::object();
  t["residual"] = res.t_residual;
  t["jacobian_assembly"] = res.t_assembly;
  t["pc_setup"] = res.t_pc_setup;
  t["ksp_solve"] = res.t_ksp;
  j["seconds"] = t;
  j["linear_solver"] = res.ksp_type + " + " + res.pc_type + " (" + res.mat_type + ")";
  j["state_file"] = "steady.state";
  j["history"] = history_json<D>(res);
  Json coarse = Json::array(); // grid sequencing, coarsest first
  for (const CoarseLevel &c : res.coarse) {
    Json l = Json::object();
    l["cells"] = (unsigned long)c.cells;
    l["nonlinear_iterations"] = c.iterations;
    l["linear_iterations"] = c.linear_iterations;
    l["residual_ratio"] = c.residual_ratio;
    l["wall_seconds"] = c.seconds;
    l["converged"] = c.converged;
    coarse.push(l);
  }
  j["coarse_grids"] = coarse;
  j["smoothed_limiter_iterations"] = res.smoothed_steps;
  Json mpi = Json::object(); // the partition (parallel/distributed_problem.hpp)
  mpi["ranks"] = res.ranks;
  mpi["max_owned_cells"] = (unsigned long)res.max_owned_cells;
  mpi["max_ghost_cells"] = (unsigned long)res.max_ghost_cells;
  j["mpi"] = mpi;
  if (res.worst_cell >= 0) {
    const CellIndex &w = p.conn.cell_index[res.worst_cell];
    Json jw = Json::object();
    jw["block"] = w.block;
    jw["i"] = w.i;
    jw["j"] = w.j;
    jw["k"] = w.k;
    j["largest_residual_cell"] = jw;
  }

  std::vector<std::vector<double>> cp_rows;
  const auto sp = surface_pressure<D, double>(p.conn, p.scheme, p.geom, p.X.data(), q.data(), p.axes.q_inf);
  for (const auto &pt : sp) cp_rows.push_back({pt.x, D == 2 ? pt.y : pt.z, pt.cp});
  // a wing: section c_p and loads at the stations, the wall c_p for planform plots
  std::vector<double> wall_cp;
  for (const auto &pt : sp) wall_cp.push_back(pt.cp);
  if (!wing.sections.empty()) {
    j["sections"] = steady_sections_json(wing, p.X, wall_cp, p.axes.alpha, flow.moment_axis);
    j["sections_conventions"] = kSectionConventions;
  }
  std::vector<std::vector<double>> hist_rows;
  for (const auto &it : res.history)
    hist_rows.push_back({double(it.iteration), it.residual, it.residual / res.r0, it.cfl, double(it.linear_iterations), it.seconds});

  PetscCall(app_event_begin("WriteOutput"));
  PetscCall(prepare_output(ctx));
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  // on more than one rank q is gathered on every rank (solve_steady): rank 0 writes
  if (rank == 0) PetscCall(guarded(PETSC_COMM_SELF, [&] {
    const std::string dir = ctx.output_dir;
    const std::string note = res.converged ? "" : "NOT CONVERGED: " + res.reason;
    write_csv(dir + "/steady_cp.csv", {"x", D == 2 ? "y" : "z", "cp"}, cp_rows, note);
    if (D == 3)
      write_csv(dir + "/steady_surface_cp.csv", surface_cp_columns(false), surface_cp_rows(wing, wall_cp, nullptr),
                "steady c_p at the wall-face centres; upper: 1 on the upper surface");
    if (!wing.sections.empty())
      write_csv(dir + "/steady_sections.csv", section_cp_columns(false), section_cp_rows(wing, p.X, wall_cp, nullptr),
                "steady c_p along the spanwise sections (cut-segment midpoints, face c_p); x_c local chord fraction");
    write_csv(dir + "/steady_history.csv", {"iteration", "residual", "ratio", "cfl", "linear_iterations", "seconds"},
              hist_rows, note);
    if (res.converged) {
      write_state(dir + "/steady.state", state_header(D, p.conn.cells, p.grid, flow), q);
    }
    if (vtk_output) write_vtk(p.grid, flow_fields<D>(p, q), dir, "steady");
    if (cgns_output && res.converged) {
      const double p_inf = pressure<D>(p.scheme.q_inf, p.scheme.gas);
      write_cgns(p.grid, {mean_flow_solution<D>("FlowSolution", q, p.scheme.gas, p_inf, p.axes.q_inf)},
                 dir + "/steady.cgns", &p.conn);
    }
  }));
  PetscCall(write_json(ctx, res.converged ? "steady.json" : "steady.unconverged.json", j));
  PetscCall(app_event_end("WriteOutput"));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm, "  CL %.6f  CD %.6f  CM %.6f  (%s after %d iterations, %.2f s)\n", L.CL, L.CD, L.CM,
                          res.converged ? "converged" : "NOT converged", res.iterations, res.wall_seconds));
  PetscCheck(res.converged, ctx.comm, PETSC_ERR_NOT_CONVERGED,
             "steady solve did not converge (%s): |R|/|R0| = %.3e after %d iterations; partial results in "
             "%s/steady.unconverged.json, earlier results left as they were",
             res.reason.c_str(), res.r / res.r0, res.iterations, ctx.output_dir.c_str());
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode app_steady(AppContext &ctx) {
  PetscLogStage stage;
  Grid grid;
  FlowSpec flow;
  SteadyOptions so;
  WingStations stations; // -wing_stations
  bool vtk_output = true, cgns_output = true;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStageRegister("Steady", &stage));
  PetscCall(PetscLogStagePush(stage));
  PetscCall(make_case_grid(ctx, &grid));
  PetscCall(read_wing_stations(ctx.comm, grid.dim, &stations)); // before any solve: a bad station costs seconds
  PetscCall(read_flow_spec(&flow));
  PetscCall(read_steady_options(&so, ctx.quiet));
  PetscCall(opt::get_bool("-steady_write_vtk", &vtk_output));
  PetscCall(opt::get_bool("-steady_write_cgns", &cgns_output));
  if (grid.dim == 2) PetscCall(run<2>(ctx, std::move(grid), flow, so, vtk_output, cgns_output, stations));
  else PetscCall(run<3>(ctx, std::move(grid), flow, so, vtk_output, cgns_output, stations));
  PetscCall(PetscLogStagePop());
  PetscCall(check_options_used(ctx, "-steady_", true));
  PetscFunctionReturn(0);
}

} // namespace sdeu
