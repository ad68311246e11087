// `sdeu lfd`: first-harmonic loads of the small-disturbance Euler equations
// in the frequency domain. Reads the steady state from <output_dir>/steady.state
// (running `sdeu-real steady` with the same arguments first when it is
// missing), writes lfd.json, lfd_cp_<mode>_k<k>.csv, lfd_gaf.txt, and VTK and
// CGNS (lfd.cgns: the mean flow and solutions <mode>_k<k>_Re / _Im) of the
// perturbation fields.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "cli/app_common.hpp"
#include "cli/options.hpp"
#include "cli/wing_sections.hpp"
#include "io/cgns_fields.hpp"
#include "cli/reference_json.hpp"
#include "cli/run_report.hpp"
#include "io/csv.hpp"
#include "io/vtk.hpp"
#include "solvers/lfd_solver.hpp"

namespace sdeu {

// declared in app_common.hpp: the Schur stage of sdeu flutter reads them too
PetscErrorCode read_lfd_options(LfdOptions *o, bool quiet) {
  std::string deformation = "blend", limiter = "linearized", reuse = "sweep";
  PetscFunctionBeginUser;
  PetscCall(opt::get_real_list("-lfd_k_red", &o->k_red, 0.0, 50.0));
  PetscCall(opt::get_string_list("-lfd_modes", &o->modes));
  PetscCall(opt::get_real("-pitch_axis", &o->pitch_axis, -2.0, 3.0));
  PetscCall(opt::get_real("-flap_hinge", &o->flap_hinge, 0.0, 1.0));
  PetscCall(opt::get_choice("-lfd_deformation", {"blend", "rigid"}, &deformation));
  PetscCall(opt::get_real("-lfd_decay_radius", &o->deformation.decay_radius, 0.0, 1e6, true));
  PetscCall(opt::get_choice("-lfd_limiter", {"linearized", "frozen"}, &limiter));
  PetscCall(opt::get_choice("-lfd_reuse", {"none", "frequency", "sweep"}, &reuse));
  PetscCall(opt::get_int("-lfd_reuse_max_its", &o->solver.rebuild_iterations, 0, 100000));
  PetscCall(opt::get_real("-lfd_rtol", &o->solver.rtol, 1e-15, 1e-1));
  PetscCall(opt::get_int("-lfd_guess_basis", &o->solver.guess_basis, 0, 1000));
  std::string precision = ilu_storage_name(o->solver.bilu_storage);
  PetscCall(opt::get_choice("-lfd_ilu_precision", {"single", "double", "half"}, &precision));
  PetscCall(opt::get_real("-lfd_ilu_relax", &o->solver.bilu_relax, 0.0, 1.0));
  PetscCall(opt::get_real("-lfd_ilu_drop", &o->solver.bilu_drop, 0.0, 1.0));
  PetscCall(opt::get_real("-lfd_ilu_real_below", &o->solver.real_below_k, 0.0, 50.0));
  PetscCall(opt::get_bool("-lfd_stack_modes", &o->solver.stack_modes));
  std::string op_precision = o->solver.single_operator ? "single" : "double";
  PetscCall(opt::get_choice("-lfd_operator_precision", {"double", "single"}, &op_precision));
  o->solver.single_operator = op_precision == "single";
  o->solver.bilu_storage = precision == "single" ? IluStorage::Single : precision == "half" ? IluStorage::Half : IluStorage::Double;
  PetscCall(opt::get_bool("-lfd_pseudo_time", &o->pseudo_time));
  using PcMatrix = LfdOptions::PcMatrix;
  std::string pcm = o->pc_matrix == PcMatrix::FirstOrder ? "first_order"
                    : o->pc_matrix == PcMatrix::Compact ? "compact" : "exact";
  PetscCall(opt::get_choice("-lfd_jacobian", {"exact", "first_order", "compact"}, &pcm));
  o->pc_matrix = pcm == "first_order" ? PcMatrix::FirstOrder : pcm == "compact" ? PcMatrix::Compact : PcMatrix::Exact;
  PetscCall(opt::get_real("-lfd_pseudo_cfl", &o->pseudo_cfl, 0.0, 1e6, true));
  o->deformation.kind = deformation == "rigid" ? Deformation::Rigid : Deformation::Blend;
  o->frozen_limiter = limiter == "frozen";
  o->solver.policy = parse_reuse_policy(reuse);
  o->quiet = quiet;
  PetscFunctionReturn(0);
}

namespace {

Json complex_json(cplx z) { return Json::pair(z.real(), z.imag()); }

std::string k_tag(double k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", k);
  return buf;
}

template <int D>
PetscErrorCode run(AppContext &ctx, Grid grid, const FlowSpec &flow, const LfdOptions &o, bool vtk_output,
                   bool cgns_output, const WingStations &stations) {
  FlowProblem<D> p;
  PetscMPIInt rank;
  std::vector<double> qbar;
  std::vector<LfdEntry> results;
  LfdSummary summary;
  PetscFunctionBeginUser;
  PetscCall(guarded(ctx.comm, [&] { p = make_flow_problem<D>(std::move(grid), flow); }));
  PetscCall(read_matching_state(ctx, p.grid, flow, D, p.conn.cells, &qbar));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm, "sdeu lfd: %s, %zu cells, Mach %g, alpha %g deg, %zu modes x %zu frequencies\n",
                          ctx.case_name.c_str(), p.conn.cells, flow.mach, flow.alpha_deg, o.modes.size(),
                          o.k_red.size()));
  PetscCall(solve_lfd<D>(ctx.comm, p, qbar, o, vtk_output || cgns_output, &results, &summary,
                         [&] { return check_options_used(ctx, "-lfd_"); }));

  Json j = Json::object();
  j["case"] = ctx.case_name;
  j["mach"] = flow.mach;
  j["alpha_deg"] = flow.alpha_deg;
  j["pitch_axis"] = o.pitch_axis;
  j["moment_axis"] = flow.moment_axis;
  put_reference(j, p.ref, p.axes);
  j["k_red_definition"] = "omega c_ref / U_inf";
  j["conventions"] = "first harmonics per unit mode amplitude (pitch per radian nose-up, plunge per c_ref up); "
                     "Re in phase with the motion, Im with its rate; CM nose-up about moment_axis";
  j["deformation"] = o.deformation.kind == Deformation::Rigid ? "rigid" : "blend";
  j["limiter"] = o.frozen_limiter ? "frozen" : "linearized";
  j["solver"] = summary.solver;
  j["cells"] = (unsigned long)p.conn.cells;
  {
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(ctx.comm, &size));
    j["ranks"] = int(size);
  }
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  Json modes = Json::array();
  for (const auto &m : o.modes) modes.push(m);
  j["modes"] = modes;
  // a wing: sections and wall c_p about the mean flow the solve linearized
  std::vector<double> wall_cp;
  WingSurface wing;
  if (D == 3)
    PetscCall(guarded(ctx.comm, [&] {
      const auto sp = surface_pressure<D, double>(p.conn, p.scheme, p.geom, p.X.data(), qbar.data(), p.axes.q_inf);
      wing = make_wing_surface(p.conn, p.X, sp, stations, &wall_cp);
    }));
  if (!wing.sections.empty()) {
    j["sections"] = section_geometry_json(wing, flow.moment_axis);
    j["sections_conventions"] = kSectionConventions;
  }
  Json list = Json::array();
  for (const auto &e : results) {
    Json r = Json::object();
    r["mode"] = e.mode;
    r["k_red"] = e.k_red;
    r["CL"] = complex_json(e.CL);
    r["CM"] = complex_json(e.CM);
    r["CD"] = complex_json(e.CD);
    Json q = Json::array();
    for (const auto &z : e.generalized_force) q.push(complex_json(z));
    r["generalized_force"] = q;
    if (!wing.sections.empty() && rank == 0) { // from the wall c_p, gathered on rank 0 (lfd_loads)
      const std::size_t jm = std::find(o.modes.begin(), o.modes.end(), e.mode) - o.modes.begin();
      PetscCall(guarded(ctx.comm, [&] {
        r["sections"] = lfd_sections_json(wing, p.X, summary.grid_perturbation.at(jm), summary.modes.at(jm), wall_cp,
                                          e.cp, p.axes.alpha, flow.moment_axis);
      }));
    }
    r["linear_iterations"] = e.linear_iterations;
    r["true_residual"] = e.true_residual;
    r["guess_residual"] = e.guess_residual;
    r["preconditioner_built"] = e.preconditioner_built;
    r["preconditioner_reuse_abandoned"] = e.reuse_abandoned;
    r["ilu_fallback_to_double"] = e.ilu_fallback;
    r["real_preconditioner"] = e.real_preconditioner;
    r["real_preconditioner_fallback"] = e.real_fallback;
    r["operator_fallback_to_double"] = e.operator_fallback;
    r["wall_seconds"] = e.wall_seconds;
    list.push(r);
  }
  j["results"] = list;
  j["seconds_jacobian_assembly"] = summary.seconds_assembly;
  j["seconds_motion_source"] = summary.seconds_source;
  j["wall_seconds"] = summary.seconds_total;

  PetscCall(app_event_begin("WriteOutput"));
  PetscCall(prepare_output(ctx));
  // on more than one rank every rank has the loads and GAFs (summed over
  // the ranks' wall faces), rank 0 the c_p and the fields (gathered there,
  // lfd_loads and solve_lfd): rank 0 writes every file, as on one rank
  if (rank == 0) PetscCall(guarded(PETSC_COMM_SELF, [&] {
    // GAF matrix Q_ij(k): generalized force in mode i due to unit motion in
    // mode j, per q∞ c (2D) or q∞ × span × chord (3D); the definition is
    // derived in mesh/mode_kinematics.hpp
    std::ostringstream gaf;
    gaf << "# sdeu generalized aerodynamic forces Q_ij(k), per q_inf and reference area (chord 1; 3D: span x chord):\n"
        << "#   Q_ij = sum_f [ d_j(F_f - p_inf S_f) . h_i(f) + (Fbar_f - p_inf Sbar_f) . H_ij(f) ] / (q_inf A)\n"
        << "# F_f wall-face force on the body (wall pressure times the area vector S_f, into the body, plus the Roe\n"
        << "# dissipation), p_inf the free-stream pressure (gauge loads: the ambient does no work), d_j the first\n"
        << "# harmonic in mode j, h_i mode i's virtual displacement at the face, H_ij = d2x/dxi_i dxi_j (symmetric)\n"
        << "# the change of h_i when the body moves in mode j: frames plunge > pitch > flap > file, an outer mode o\n"
        << "# with linear part G_o about its axis a_o gives H_on = G_o (x_n(x) - x_n(a_o)); zero among plunge and\n"
        << "# file modes. Hence Q_pitch,j = CM~_j when pitch_axis = moment_axis, Q_plunge,j = d_j(CL cos a + CD sin a).\n"
        << "# Units per unit amplitude: pitch and flap per radian (nose-up, trailing edge down), plunge per chord (up);\n"
        << "# Re in phase with the motion, Im with its rate (x = xbar + x~ e^{i w t}).\n"
        << "# columns: k_red i j Re(Q_ij) Im(Q_ij); modes:";
    for (std::size_t m = 0; m < o.modes.size(); ++m) gaf << " " << m << "=" << o.modes[m];
    gaf << "\n";
    for (const auto &e : results) {
      const std::size_t jm = std::find(o.modes.begin(), o.modes.end(), e.mode) - o.modes.begin();
      for (std::size_t i = 0; i < e.generalized_force.size(); ++i) {
        char line[160];
        std::snprintf(line, sizeof line, "%.6g %zu %zu %.12e %.12e\n", e.k_red, i, jm, e.generalized_force[i].real(),
                      e.generalized_force[i].imag());
        gaf << line;
      }
    }
    write_file_atomically(ctx.output_dir + "/lfd_gaf.txt", gaf.str());
    for (const auto &e : results) {
      std::vector<std::vector<double>> rows;
      for (std::size_t f = 0; f < e.cp.size(); ++f)
        rows.push_back({summary.cp_x[f], summary.cp_y[f], summary.cp_mean[f], e.cp[f].real(), e.cp[f].imag()});
      const std::string stem = "lfd_cp_" + e.mode.substr(0, e.mode.find(':')) + "_k" + k_tag(e.k_red);
      write_csv(ctx.output_dir + "/" + stem + ".csv", {"x", D == 2 ? "y" : "z", "cp_mean", "cp_re", "cp_im"}, rows,
                "first-harmonic surface pressure per unit mode amplitude, mode " + e.mode + ", k_red " + k_tag(e.k_red));
      const std::string tag = e.mode.substr(0, e.mode.find(':')) + "_k" + k_tag(e.k_red);
      const std::string what = "first harmonic per unit mode amplitude, mode " + e.mode + ", k_red " + k_tag(e.k_red);
      if (D == 3)
        write_csv(ctx.output_dir + "/lfd_surface_cp_" + tag + ".csv", surface_cp_columns(true),
                  surface_cp_rows(wing, wall_cp, &e.cp), "wall-face c_p, " + what);
      if (!wing.sections.empty())
        write_csv(ctx.output_dir + "/lfd_sections_" + tag + ".csv", section_cp_columns(true),
                  section_cp_rows(wing, p.X, wall_cp, &e.cp), "c_p along the spanwise sections, " + what);
      if (vtk_output && !e.field.empty()) {
        CellField fr{"q_re", 1, {}}, fi{"q_im", 1, {}};
        std::vector<CellField> fields;
        const char *names[5] = {"density", "momentum_x", "momentum_y", "momentum_z", "energy"};
        for (int m = 0; m < D + 2; ++m) {
          const std::string nm = names[D == 2 && m == 3 ? 4 : m];
          CellField a{nm + "_re", 1, {}}, b{nm + "_im", 1, {}};
          for (std::size_t c = 0; c < p.conn.cells; ++c) {
            a.values.push_back(e.field[(D + 2) * c + m].real());
            b.values.push_back(e.field[(D + 2) * c + m].imag());
          }
          fields.push_back(a);
          fields.push_back(b);
        }
        write_vtk(p.grid, fields, ctx.output_dir, "lfd_" + e.mode.substr(0, e.mode.find(':')) + "_k" + k_tag(e.k_red));
      }
    }
    if (cgns_output) {
      const Gas &gas = p.scheme.gas;
      std::vector<CgnsSolution> sols = {
          mean_flow_solution<D>("MeanFlow", qbar, gas, pressure<D>(p.scheme.q_inf, gas), p.axes.q_inf)};
      for (const auto &e : results) {
        // <mode>_k<k>; a mode name repeated before the ':' gets its index
        std::string stem = e.mode.substr(0, e.mode.find(':'));
        const auto same = std::count_if(o.modes.begin(), o.modes.end(),
                                        [&](const std::string &m) { return m.substr(0, m.find(':')) == stem; });
        if (same > 1) stem += std::to_string(std::find(o.modes.begin(), o.modes.end(), e.mode) - o.modes.begin());
        for (auto &s : perturbation_solutions<D>(stem + "_k" + k_tag(e.k_red), e.field, qbar, gas, p.axes.q_inf))
          sols.push_back(std::move(s));
      }
      write_cgns(p.grid, sols, ctx.output_dir + "/lfd.cgns", &p.conn);
    }
  }));
  PetscCall(write_json(ctx, "lfd.json", j));
  PetscCall(app_event_end("WriteOutput"));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm, "  %zu solves in %.2f s (Jacobian %.2f s, motion sources %.2f s); %s\n",
                          results.size(), summary.seconds_total, summary.seconds_assembly, summary.seconds_source,
                          summary.solver.c_str()));
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode app_lfd(AppContext &ctx) {
  PetscLogStage stage;
  Grid grid;
  FlowSpec flow;
  LfdOptions o;
  WingStations stations; // -wing_stations
  bool vtk_output = true, cgns_output = true;
  PetscFunctionBeginUser;
  // registered once per process: sdeu flutter runs lfd once per Mach number
  PetscCall(PetscLogStageGetId("FrequencyDomain", &stage));
  if (stage < 0) PetscCall(PetscLogStageRegister("FrequencyDomain", &stage));
  PetscCall(PetscLogStagePush(stage));
  // a stage of `sdeu run`: the report starts now, beside the solves (run_report.hpp)
  ReportProcess report;
  if (ctx.caller == "run") PetscCall(report.start(ctx));
  PetscCall(make_case_grid(ctx, &grid));
  PetscCall(read_wing_stations(ctx.comm, grid.dim, &stations)); // before any solve: a bad station costs seconds
  PetscCall(read_flow_spec(&flow));
  PetscCall(read_lfd_options(&o, ctx.quiet));
  PetscCall(opt::get_bool("-lfd_write_vtk", &vtk_output));
  PetscCall(opt::get_bool("-lfd_write_cgns", &cgns_output));
  PetscCall(ensure_steady_state(ctx));
  if (grid.dim == 2) PetscCall(run<2>(ctx, std::move(grid), flow, o, vtk_output, cgns_output, stations));
  else PetscCall(run<3>(ctx, std::move(grid), flow, o, vtk_output, cgns_output, stations));
  PetscCall(PetscLogStagePop());
  PetscCall(check_options_used(ctx, "-lfd_", true));
  if (ctx.caller == "run") PetscCall(report.finish(ctx));
  PetscFunctionReturn(0);
}

} // namespace sdeu
