// `sdeu flutter`: flutter speed and frequency of a typical section (pitch-
// plunge, solvers/flutter_model.hpp) from sdeu's GAFs, over Mach numbers.
// Per Mach number M of -flutter_mach:
//   1. the lfd sub-command itself (app_lfd) with -mach M, the modes
//      plunge,pitch about the elastic axis x/c = (1 + a)/2 and the k list,
//      in <output_dir>/mach_M; it runs `sdeu-real steady` first, as `sdeu lfd`
//      does when steady.state is missing (ensure_steady_state: under mpirun
//      a spawned job of as many processes, parallel/spawned_stage.hpp);
//   2. the flutter solution (solvers/flutter_solver.hpp) on the spline of
//      lfd_gaf.txt; unless -flutter_k_red is given, the k interval holding
//      k_f is refined (two more k at its thirds, computed by the lfd
//      operator kept in this process, cli/flutter_schur_stage.hpp, and
//      appended to lfd_gaf.txt) and the solution repeated on the merged
//      list, until V_f changes by less than -flutter_refine_tol (at most 3
//      passes);
//   3. with -flutter_method schur, each p-k point refined on the coupled
//      aeroelastic eigenproblem (cli/flutter_schur_stage.hpp, no refinement
//      of the table in step 2);
// then flutter.json, summary.txt and the figures (scripts/plot_flutter.py).
// A Mach number whose steady or lfd solve fails is reported and skipped.
// On N MPI ranks every stage is distributed; every rank has the GAFs (summed
// over the ranks, solvers/lfd_solver.cpp) and the same flutter solution;
// rank 0 writes the files.
#include <sys/stat.h>

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cli/app_common.hpp"
#include "cli/flutter_schur_stage.hpp"
#include "cli/options.hpp"
#include "physics/theodorsen.hpp"
#include "solvers/flutter_report.hpp"
#include "solvers/flutter_structure_file.hpp"

namespace sdeu {

namespace {

// the first sweep: dense at the low k of transonic flutter, up to the
// apparent-mass range of the pitch branch at low speed
const std::vector<double> kDefaultK = {0, 0.025, 0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0};

struct FlutterCase {
  TypicalSection section;
  std::string structure_file; // -flutter_structure: a modal model instead of the section
  FlutterStructure structure; // the section's (N = 2) or the file's
  FlutterOptions solve;
  std::string method = "pk", aero = "sdeu";
  std::vector<double> machs, k_red;
  bool refine = true, plots = true;
  double refine_tol = 2e-3;
};

PetscErrorCode read_flutter_options(FlutterCase *c) {
  TypicalSection &s = c->section;
  std::vector<double> range;
  PetscFunctionBeginUser;
  PetscCall(read_typical_section(&s));
  PetscCall(opt::get_choice("-flutter_method", {"pk", "k", "schur"}, &c->method));
  PetscCall(opt::get_choice("-flutter_aero", {"sdeu", "theodorsen"}, &c->aero));
  c->solve.method = c->method == "k" ? FlutterMethod::K : FlutterMethod::PK;
  c->solve.speed_min = 0.05, c->solve.speed_max = 2.0, c->solve.speeds = 400;
  PetscCall(opt::get_real_list("-flutter_speed_range", &range, 0.0, 1e3));
  PetscCheck(range.empty() || (range.size() == 2 && range[0] > 0 && range[1] > range[0]), PETSC_COMM_WORLD,
             PETSC_ERR_USER_INPUT, "option -flutter_speed_range takes VMIN,VMAX with 0 < VMIN < VMAX (speed index)");
  if (range.size() == 2) c->solve.speed_min = range[0], c->solve.speed_max = range[1];
  PetscCall(opt::get_int("-flutter_speeds", &c->solve.speeds, 3, 100000));
  double mach = 0.5;
  PetscCall(opt::get_real("-mach", &mach, 0.0, 10.0, true));
  c->machs = {mach};
  PetscCall(opt::get_real_list("-flutter_mach", &c->machs, 0.0, 10.0));
  for (double m : c->machs) PetscCheck(m > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "option -flutter_mach: Mach %g is not > 0", m);
  c->k_red = kDefaultK;
  // schur needs the table only for its starting points: no refinement
  c->refine = !opt::has("-flutter_k_red") && c->method != "schur";
  PetscCall(opt::get_real_list("-flutter_k_red", &c->k_red, 0.0, 50.0));
  PetscCheck(c->k_red.size() >= 2, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "option -flutter_k_red: at least 2 reduced frequencies are needed for the spline (got %zu)", c->k_red.size());
  PetscCall(opt::get_bool("-flutter_refine", &c->refine));
  PetscCall(opt::get_real("-flutter_refine_tol", &c->refine_tol, 0.0, 1.0, true));
  PetscCall(opt::get_bool("-flutter_plots", &c->plots));
  PetscCall(opt::get_string("-flutter_structure", &c->structure_file));
  if (c->structure_file.empty()) c->structure = section_structure(s);
  else {
    PetscCall(guarded(PETSC_COMM_WORLD, [&] { c->structure = read_flutter_structure(c->structure_file); }));
    PetscCheck(c->aero == "sdeu", PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "option -flutter_aero theodorsen is for the typical section, not with -flutter_structure %s",
               c->structure_file.c_str());
  }
  PetscFunctionReturn(0);
}

std::string list_text(const std::vector<double> &v) {
  std::string s;
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.10g", v[i]);
    s += (i ? "," : "") + std::string(buf);
  }
  return s;
}

// The options one Mach number's stages see: in this process's options
// database (for app_lfd) and on the steady stage's command line (ctx.argv,
// read by ensure_steady_state).
struct StageOptions {
  std::vector<std::string> text;
  std::vector<char *> argv;
};

PetscErrorCode set_stage_options(AppContext &ctx, const std::vector<std::pair<std::string, std::string>> &kv,
                                 const std::vector<std::string> &base, StageOptions *so) {
  PetscFunctionBeginUser;
  so->text = base;
  for (const auto &[k, v] : kv) {
    PetscCall(PetscOptionsSetValue(nullptr, k.c_str(), v.c_str()));
    so->text.push_back(k), so->text.push_back(v);
  }
  so->argv.clear();
  for (auto &t : so->text) so->argv.push_back(const_cast<char *>(t.c_str()));
  so->argv.push_back(nullptr);
  ctx.argc = int(so->argv.size()) - 1;
  ctx.argv = so->argv.data();
  PetscFunctionReturn(0);
}

// One lfd sweep (and the steady solve before it when the state is missing)
PetscErrorCode run_lfd(AppContext &ctx, const std::vector<double> &ks, const std::vector<std::string> &base,
                       const std::vector<std::pair<std::string, std::string>> &common, StageOptions *so,
                       double *seconds) {
  auto kv = common;
  kv.push_back({"-lfd_k_red", list_text(ks)});
  const auto t0 = std::chrono::steady_clock::now();
  PetscFunctionBeginUser;
  PetscCall(set_stage_options(ctx, kv, base, so));
  PetscCall(app_lfd(ctx));
  *seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PetscFunctionReturn(0);
}

std::string read_text(const std::string &path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The GAF table of lfd_gaf.txt, which rank 0 writes: read there and sent to
// the other ranks (no rank reads a file another rank wrote: a cluster's
// file system need not show it to them yet).
PetscErrorCode read_gaf_table(MPI_Comm comm, const std::string &path, const std::vector<std::string> &modes,
                              GafTable *table) {
  PetscMPIInt rank;
  std::string text;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) text = read_text(path);
  unsigned long n = text.size();
  PetscCallMPI(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, comm));
  text.resize(n);
  PetscCallMPI(MPI_Bcast(text.data(), int(n), MPI_CHAR, 0, comm));
  PetscCall(guarded(comm, [&] { *table = read_gaf_text(text, path, modes); }));
  PetscFunctionReturn(0);
}

// solve_flutter on the table of <dir>/lfd_gaf.txt
PetscErrorCode flutter_from_gaf_file(MPI_Comm comm, const FlutterCase &c, const std::string &dir, FlutterResult *out) {
  GafTable table;
  PetscFunctionBeginUser;
  PetscCall(read_gaf_table(comm, dir + "/lfd_gaf.txt", c.structure.lfd_modes, &table));
  PetscCall(guarded(comm, [&] { *out = solve_flutter(c.structure, table, c.solve); }));
  PetscFunctionReturn(0);
}

// The GAFs at more reduced frequencies from the lfd operator kept in this
// process (created at the first call: no new grid, Jacobian or sweep for
// each refinement pass), appended to lfd_gaf.txt in its own format.
PetscErrorCode in_process_gafs(AppContext &ctx, const FlutterCase &c,
                               const std::vector<std::pair<std::string, std::string>> &common,
                               const std::vector<std::string> &base, const std::vector<double> &ks, StageOptions *so,
                               std::unique_ptr<FlowStage> *flow, double *seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  PetscFunctionBeginUser;
  if (!*flow) {
    PetscCall(set_stage_options(ctx, common, base, so));
    PetscCall(FlowStage::create(ctx, c.structure, flow));
  }
  std::string lines;
  for (double k : ks) {
    Eigen::MatrixXcd Q;
    PetscCall((*flow)->gaf(std::complex<double>(0.0, k), &Q, nullptr));
    for (Eigen::Index j = 0; j < Q.cols(); ++j)
      for (Eigen::Index i = 0; i < Q.rows(); ++i) {
        char line[160];
        std::snprintf(line, sizeof line, "%.6g %d %d %.12e %.12e\n", k, int(i), int(j), Q(i, j).real(), Q(i, j).imag());
        lines += line;
      }
  }
  const std::string path = ctx.output_dir + "/lfd_gaf.txt";
  PetscMPIInt rank; // every rank has the GAFs (summed over the ranks); rank 0 writes
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  if (!lines.empty() && rank == 0)
    PetscCall(guarded(PETSC_COMM_SELF, [&] { write_file_atomically(path, read_text(path) + lines); }));
  *seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PetscFunctionReturn(0);
}

// Theodorsen's incompressible GAFs (physics/theodorsen.hpp) on 301 points
// of [0, the largest k of the list]: the reference of -flutter_aero theodorsen
GafTable theodorsen_table(const FlutterCase &c) {
  std::vector<double> ks;
  std::vector<Matrix2c> qs;
  const double k_max = *std::max_element(c.k_red.begin(), c.k_red.end());
  for (int i = 0; i <= 300; ++i) {
    const TheodorsenGaf g = theodorsen_gaf(k_max * i / 300.0, c.section.pitch_axis());
    Matrix2c q;
    q << g.q[0][0], g.q[0][1], g.q[1][0], g.q[1][1];
    ks.push_back(k_max * i / 300.0), qs.push_back(q);
  }
  return GafTable(ks, qs);
}

PetscErrorCode flutter_at_mach(AppContext &ctx, const FlutterCase &c, double mach, const std::vector<std::string> &base,
                               FlutterMachResult *out) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  StageOptions so;
  char pa[32], mt[32];
  std::snprintf(pa, sizeof pa, "%.10g", c.section.pitch_axis());
  std::snprintf(mt, sizeof mt, "%.10g", mach);
  // the section: plunge and pitch about its elastic axis; a modal model:
  // its modes, the axes as the case gives them
  std::string mode_list;
  for (const auto &m : c.structure.lfd_modes) mode_list += (mode_list.empty() ? "" : ",") + m;
  std::vector<std::pair<std::string, std::string>> common = {
      {"-mach", mt}, {"-lfd_modes", mode_list}, {"-output_dir", ctx.output_dir}};
  if (c.structure_file.empty()) common.insert(common.end(), {{"-pitch_axis", pa}, {"-moment_axis", pa}});
  PetscFunctionBeginUser;
  out->mach = mach;
  out->k_red = c.k_red;
  if (c.aero == "theodorsen") {
    PetscCall(guarded(ctx.comm, [&] { out->result = solve_flutter(c.section, theodorsen_table(c), c.solve); }));
    out->seconds_total = std::chrono::duration<double>(clock::now() - t0).count();
    PetscFunctionReturn(0);
  }
  PetscCall(run_lfd(ctx, c.k_red, base, common, &so, &out->seconds_lfd));
  const std::string dir = ctx.output_dir;
  std::unique_ptr<FlowStage> flow; // the lfd operator in this process, for refinement and schur
  PetscCall(flutter_from_gaf_file(ctx.comm, c, dir, &out->result));
  // refinement passes: the k interval holding k_f cut in thirds, until V_f
  // changes by less than -flutter_refine_tol (relative) or after 3 passes
  for (int pass = 0; c.refine && pass < 3 && !out->result.flutter.empty(); ++pass) {
    const double kf = out->result.flutter.front().k_red, vf = out->result.flutter.front().speed_index;
    std::vector<double> ks = out->k_red, extra;
    std::sort(ks.begin(), ks.end());
    for (std::size_t i = 0; i + 1 < ks.size(); ++i)
      if (ks[i] <= kf && kf <= ks[i + 1]) {
        const double h = ks[i + 1] - ks[i];
        extra = {ks[i] + h / 3.0, ks[i] + 2.0 * h / 3.0};
      }
    if (extra.empty()) break; // k_f outside the list: reported as extrapolated
    out->speed_index_before_refinement = vf;
    PetscCall(in_process_gafs(ctx, c, common, base, extra, &so, &flow, &out->seconds_lfd));
    PetscCall(flutter_from_gaf_file(ctx.comm, c, dir, &out->result));
    out->k_red.insert(out->k_red.end(), extra.begin(), extra.end());
    out->refinement_passes = pass + 1;
    if (out->result.flutter.empty() || std::abs(out->result.flutter.front().speed_index - vf) < c.refine_tol * vf) break;
  }
  // schur: each p-k point refined on the coupled eigenproblem, the lfd
  // operator at complex Laplace variables (no k table)
  if (c.method == "schur" && !out->result.flutter.empty()) {
    PetscCall(in_process_gafs(ctx, c, common, base, {}, &so, &flow, &out->seconds_lfd));
    PetscCall(schur_flutter_stage(ctx, c.structure, *flow, out));
    out->result.method = "schur";
  }
  out->seconds_total = std::chrono::duration<double>(clock::now() - t0).count();
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode app_flutter(AppContext &ctx) {
  FlutterCase c;
  std::vector<FlutterMachResult> results;
  PetscFunctionBeginUser;
  PetscCall(read_flutter_options(&c));
  // a misspelled option is an error now, not after the first steady solve
  PetscCall(check_options_used(ctx, nullptr));
  if (!opt::has("-lfd_write_vtk")) PetscCall(PetscOptionsSetValue(nullptr, "-lfd_write_vtk", "false"));
  const std::string top = ctx.output_dir;
  const std::vector<std::string> base(ctx.argv, ctx.argv + ctx.argc); // argv[0] and the user's options
  char **user_argv = ctx.argv;
  const int user_argc = ctx.argc;
  if (!ctx.caller.size()) ctx.caller = "flutter"; // the stages accept flutter's options
  for (double mach : c.machs) {
    char tag[48];
    std::snprintf(tag, sizeof tag, "/mach_%.4g", mach);
    ctx.output_dir = top + tag;
    // the Mach number's directory before its first stage: the grid cache and
    // the stages write there
    PetscCall(prepare_output(ctx));
    FlutterMachResult r;
    r.mach = mach;
    if (!ctx.quiet) PetscCall(PetscPrintf(ctx.comm, "sdeu flutter: Mach %g in %s\n", mach, ctx.output_dir.c_str()));
    const PetscErrorCode ierr = flutter_at_mach(ctx, c, mach, base, &r);
    if (ierr) {
      r.status = "failed (steady, lfd or flutter solve; see the messages above)";
      r.result = FlutterResult{};
      r.result.method = c.method;
      PetscCall(PetscPrintf(ctx.comm, "sdeu flutter: Mach %g failed; going on with the other Mach numbers\n", mach));
    } else if (!ctx.quiet) {
      if (r.result.flutter.empty())
        PetscCall(PetscPrintf(ctx.comm, "sdeu flutter: Mach %g: no flutter for speed index %g ... %g\n", mach,
                              c.solve.speed_min, c.solve.speed_max));
      else
        PetscCall(PetscPrintf(ctx.comm, "sdeu flutter: Mach %g: V_f = %.5f, w_f/w_alpha = %.5f, k_f = %.5f (%.1f s)\n",
                              mach, r.result.flutter.front().speed_index, r.result.flutter.front().frequency_ratio,
                              r.result.flutter.front().k_red, r.seconds_total));
      if (r.result.divergence_speed_index > 0)
        PetscCall(PetscPrintf(ctx.comm, "sdeu flutter: Mach %g: divergence at V = %.5f\n", mach,
                              r.result.divergence_speed_index));
    }
    results.push_back(r);
  }
  ctx.output_dir = top;
  ctx.argv = user_argv, ctx.argc = user_argc;
  const bool modal = !c.structure_file.empty();
  const Json structure = modal ? structure_json(c.structure, c.structure_file) : structure_json(c.section);
  const std::string text = modal ? structure_text(c.structure, c.structure_file) : structure_text(c.section);
  PetscCall(write_json(ctx, "flutter.json", flutter_json(ctx.case_name, structure, c.method, results)));
  const std::string summary = flutter_summary(ctx.case_name, text, c.method, results);
  PetscMPIInt rank; // rank 0 writes the files and draws the figures (from flutter.json)
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  if (rank == 0) PetscCall(guarded(PETSC_COMM_SELF, [&] { write_file_atomically(top + "/summary.txt", summary); }));
  if (!ctx.quiet) PetscCall(PetscPrintf(ctx.comm, "\n%s", summary.c_str()));
  if (c.plots) {
    int rc = 0;
    if (rank == 0) {
      const std::string cmd = std::string("python3 '") + SDEU_SCRIPTS_DIR + "/plot_flutter.py' '" + top + "'";
      rc = std::system(cmd.c_str());
    }
    PetscCallMPI(MPI_Bcast(&rc, 1, MPI_INT, 0, ctx.comm));
    PetscCheck(rc == 0, ctx.comm, PETSC_ERR_LIB, "plot_flutter.py failed (exit %d) on %s", WEXITSTATUS(rc), top.c_str());
  }
  PetscCall(check_options_used(ctx, nullptr, true));
  bool any = false;
  for (const auto &r : results) any = any || r.status == "ok";
  PetscCheck(any, ctx.comm, PETSC_ERR_NOT_CONVERGED, "sdeu flutter: every Mach number failed");
  PetscFunctionReturn(0);
}

} // namespace sdeu
