#include "cli/app_common.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/options.hpp"
#include "cli/program_dir.hpp"
#include "io/grid_cache.hpp"
#include "mesh/connectivity.hpp"
#include "mesh/grid_quality.hpp"
#include "parallel/spawned_stage.hpp"

namespace sdeu {

PetscErrorCode read_grid_spec(GridSpec *s) {
  PetscFunctionBeginUser;
  PetscCall(opt::get_string("-grid_airfoil", &s->airfoil));
  PetscCall(opt::get_string("-grid_file", &s->file));
  PetscCall(opt::get_string("-grid_wing", &s->wing));
  PetscCall(opt::get_int("-grid_nk", &s->nk, 3, 100000));
  PetscCall(opt::get_int("-grid_nk_wing", &s->nk_wing, 2, 100000));
  PetscCall(opt::get_real("-grid_span_farfield", &s->span_farfield, 0.0, 1e6, true));
  PetscCall(opt::get_real("-grid_root_spacing", &s->root_spacing, 0.0, 1.0, true));
  PetscCall(opt::get_real("-grid_tip_spacing", &s->tip_spacing, 0.0, 1.0, true));
  PetscCall(opt::get_int("-grid_ni", &s->ni, 4, 100000));
  PetscCall(opt::get_int("-grid_nj", &s->nj, 2, 100000));
  PetscCall(opt::get_int("-grid_ni_wake", &s->ni_wake, 1, 100000));
  PetscCall(opt::get_int("-grid_ni_airfoil", &s->ni_airfoil, 2, 100000));
  PetscCall(opt::get_real("-grid_farfield", &s->farfield, 1.0, 1e6));
  PetscCall(opt::get_real("-grid_wall_spacing", &s->wall_spacing, 0.0, 1.0, true));
  PetscCall(opt::get_real("-grid_le_spacing", &s->le_spacing, 0.0, 1.0, true));
  PetscCall(opt::get_real("-grid_te_spacing", &s->te_spacing, 0.0, 1.0, true));
  std::vector<double> band;
  PetscCall(opt::get_real_list("-grid_band", &band, 0.0, 1.0));
  if (!band.empty()) {
    PetscCheck(band.size() == 2 && band[0] < band[1], PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "option -grid_band takes X0,X1 with 0 <= X0 < X1 <= 1");
    s->band_x0 = band[0];
    s->band_x1 = band[1];
  }
  PetscCall(opt::get_real("-grid_band_spacing", &s->band_spacing, 0.0, 1.0, true));
  PetscCall(opt::get_bool("-grid_blunt_te", &s->blunt_te));
  PetscCall(opt::get_int("-grid_smoothing_iterations", &s->smoothing_iterations, 0, 1000000));
  PetscCall(opt::get_real("-grid_extrude", &s->extrude, 0.0, 1e6));
  PetscCall(opt::get_int("-grid_extrude_nk", &s->extrude_layers, 1, 100000));
  PetscCheck(s->extrude_layers == 1 || s->extrude > 0.0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "option -grid_extrude_nk %d needs -grid_extrude DEPTH (the depth the layers divide)", s->extrude_layers);
  PetscCall(opt::get_real("-grid_pitch", &s->pitch_deg, -30.0, 30.0));
  PetscCall(opt::get_real("-grid_pitch_axis", &s->pitch_axis, -2.0, 3.0));
  PetscFunctionReturn(0);
}

PetscErrorCode read_flow_spec(FlowSpec *s) {
  PetscFunctionBeginUser;
  PetscCall(opt::get_real("-mach", &s->mach, 0.0, 50.0, true));
  PetscCall(opt::get_real("-alpha", &s->alpha_deg, -30.0, 30.0));
  PetscCall(opt::get_real("-gamma", &s->gamma, 1.0, 5.0 / 3.0 + 1e-12, true));
  PetscCall(opt::get_real("-moment_axis", &s->moment_axis, -10.0, 10.0));
  PetscCall(opt::get_real("-ref_chord", &s->ref_chord, 0.0, 1e12, true));
  PetscCall(opt::get_real("-ref_area", &s->ref_area, 0.0, 1e24, true));
  PetscCall(opt::get_real("-flux_entropy_fix", &s->entropy_fix, 0.0, 0.5));
  PetscCall(opt::get_int("-muscl_order", &s->muscl_order, 1, 2));
  PetscCall(opt::get_real("-muscl_limiter_k", &s->limiter_k, 0.0, 1e3));
  PetscCall(opt::get_bool("-farfield_vortex", &s->farfield_vortex));
  PetscFunctionReturn(0);
}

PetscErrorCode read_typical_section(TypicalSection *s) {
  std::vector<double> damping;
  PetscFunctionBeginUser;
  PetscCall(opt::get_real("-flutter_a", &s->a, -4.0, 4.0));
  PetscCall(opt::get_real("-flutter_xalpha", &s->x_alpha, -4.0, 4.0));
  PetscCall(opt::get_real("-flutter_ralpha2", &s->r_alpha2, 0.0, 100.0, true));
  PetscCall(opt::get_real("-flutter_omega_ratio", &s->omega_ratio, 0.0, 100.0, true));
  PetscCall(opt::get_real("-flutter_mu", &s->mu, 0.0, 1e6, true));
  PetscCall(opt::get_real_list("-flutter_damping", &damping, 0.0, 1.0));
  PetscCheck(damping.empty() || damping.size() == 2, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "option -flutter_damping takes g_h,g_alpha (got %zu values)", damping.size());
  if (damping.size() == 2) s->g_h = damping[0], s->g_alpha = damping[1];
  PetscCall(guarded(PETSC_COMM_WORLD, [&] { check_typical_section(*s); }));
  PetscFunctionReturn(0);
}

PetscErrorCode make_case_grid(const AppContext &ctx, Grid *grid) {
  GridSpec spec;
  bool use_cache = true;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCall(app_event_begin("GridMake"));
  PetscCall(read_grid_spec(&spec));
  PetscCall(opt::get_bool("-grid_cache", &use_cache));
  // a grid read from a file is not generated: nothing to save
  use_cache = use_cache && spec.file.empty();
  const std::string path = ctx.output_dir + "/grid.cache";
  std::string sig;
  if (use_cache) {
    sig = grid_cache_signature(spec, {program_dir() + "/sdeu-real", program_dir() + "/sdeu-complex"});
    if (read_grid_cache(path, sig, grid)) {
      PetscCall(app_event_end("GridMake"));
      PetscFunctionReturn(0);
    }
  }
  PetscCall(guarded(ctx.comm, [&] { *grid = make_grid(spec); }));
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  if (use_cache && rank == 0) PetscCall(guarded(ctx.comm, [&] { write_grid_cache(path, sig, *grid); }));
  PetscCall(app_event_end("GridMake"));
  PetscFunctionReturn(0);
}

PetscErrorCode app_event(const char *name, PetscLogEvent *event) {
  static PetscClassId id = 0;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventGetId(name, event));
  if (*event >= 0) PetscFunctionReturn(0);
  if (!id) PetscCall(PetscClassIdRegister("sdeu application", &id));
  PetscCall(PetscLogEventRegister(name, id, event));
  PetscFunctionReturn(0);
}

PetscErrorCode app_event_log(const char *name, bool begin) {
  PetscLogEvent e;
  PetscFunctionBeginUser;
  PetscCall(app_event(name, &e));
  if (begin) PetscCall(PetscLogEventBegin(e, 0, 0, 0, 0));
  else PetscCall(PetscLogEventEnd(e, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode prepare_output(const AppContext &ctx) {
  PetscFunctionBeginUser;
  PetscCall(guarded(ctx.comm, [&] { make_output_directory(ctx.output_dir); }));
  PetscFunctionReturn(0);
}

StateHeader state_header(int dim, std::size_t cells, const Grid &grid, const FlowSpec &flow) {
  StateHeader h;
  h.dim = dim;
  h.cells = cells;
  h.nvar = dim + 2;
  h.mach = flow.mach;
  h.alpha_deg = flow.alpha_deg;
  h.gamma = flow.gamma;
  h.muscl_order = flow.muscl_order;
  h.limiter_k = flow.limiter_k;
  h.entropy_fix = flow.entropy_fix;
  h.farfield_vortex = flow.farfield_vortex;
  h.grid_signature = grid_signature(grid);
  return h;
}

PetscErrorCode read_matching_state(const AppContext &ctx, const Grid &grid, const FlowSpec &flow, int dim,
                                   std::size_t cells, std::vector<double> *q) {
  StateHeader found;
  PetscFunctionBeginUser;
  const std::string path = ctx.output_dir + "/steady.state";
  PetscCall(guarded(ctx.comm, [&] { *q = read_state(path, &found); }));
  const std::string why = state_mismatch(found, state_header(dim, cells, grid, flow));
  PetscCheck(why.empty(), ctx.comm, PETSC_ERR_USER_INPUT,
             "steady state %s is not a solution of this run's problem: %s; rerun sdeu steady with the same options "
             "(or delete the file: sdeu %s then computes it)",
             path.c_str(), why.c_str(), ctx.command.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode ensure_steady_state(const AppContext &ctx) {
  struct stat st;
  bool run_steady = true;
  PetscFunctionBeginUser;
  const std::string path = ctx.output_dir + "/steady.state";
  // one decision for all ranks (the spawn below is collective): present when every rank sees it
  int present = ::stat(path.c_str(), &st) == 0, everywhere = 0;
  PetscCallMPI(MPI_Allreduce(&present, &everywhere, 1, MPI_INT, MPI_LAND, ctx.comm));
  if (everywhere) PetscFunctionReturn(0);
  PetscCall(opt::get_bool("-lfd_steady_command", &run_steady));
  PetscCheck(run_steady, ctx.comm, PETSC_ERR_FILE_OPEN, "steady state %s is missing (run sdeu steady first)",
             path.c_str());
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(ctx.comm, &size));
  PetscCall(PetscPrintf(ctx.comm, "sdeu %s: %s is missing; running the steady solve first%s\n", ctx.command.c_str(),
                        path.c_str(), size > 1 ? " (a spawned job of as many MPI processes)" : ""));
  const std::string prog = program_dir() + "/sdeu-real";
  std::vector<std::string> args = {"steady"};
  if (!ctx.case_file.empty()) args.push_back(ctx.case_file);
  // the user asked for this command's results, not for the mean flow's fields
  // (lfd.cgns holds the mean flow too): no VTK or CGNS of the steady solve
  // unless asked for (the case file or the command line)
  for (const char *field_output : {"-steady_write_vtk", "-steady_write_cgns"})
    if (!opt::has(field_output)) {
      args.push_back(field_output);
      args.push_back("false");
    }
  for (int i = 1; i < ctx.argc; ++i) args.push_back(ctx.argv[i]);
  // the steady solve accepts this command's options on its command line (see check_command_line)
  args.push_back("-sdeu_caller");
  args.push_back(ctx.caller.empty() ? ctx.command : ctx.caller);
  int code = 0;
  // under mpirun a forked solve would be a one-process job of its own on
  // every rank (and fails to start MPI): the stage is spawned as a job of
  // this one's size instead (parallel/spawned_stage.hpp); a process started
  // without a launcher: a child process
  if (size > 1 || started_by_launcher()) PetscCall(run_spawned_stage(ctx.comm, prog, args, &code));
  else {
    args.insert(args.begin(), prog);
    std::vector<char *> cargs;
    for (auto &a : args) cargs.push_back(const_cast<char *>(a.c_str()));
    cargs.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execv(prog.c_str(), cargs.data());
      std::_Exit(127);
    }
    int status = 0;
    if (pid > 0) ::waitpid(pid, &status, 0);
    code = pid > 0 && WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  }
  PetscCheck(code == 0, ctx.comm, PETSC_ERR_NOT_CONVERGED, "the steady solve needed by %s failed (see its messages above)",
             ctx.command.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode write_json(const AppContext &ctx, const std::string &file, const Json &j) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  if (rank == 0) PetscCall(guarded(ctx.comm, [&] { write_file_atomically(ctx.output_dir + "/" + file, j.dump()); }));
  PetscFunctionReturn(0);
}

Json grid_summary(const Grid &grid) {
  const GridQuality q = assess_grid(grid);
  const Connectivity conn = build_connectivity(grid);
  std::size_t wall = 0, far = 0, sym = 0;
  for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f)
    (conn.faces[f].boundary == int(BoundaryKind::Wall) ? wall : conn.faces[f].boundary == int(BoundaryKind::FarField) ? far : sym)++;
  Json j = Json::object();
  j["dim"] = grid.dim;
  j["cells"] = (unsigned long)grid.cell_count();
  j["nodes"] = (unsigned long)grid.node_count();
  Json blocks = Json::array();
  for (const auto &b : grid.blocks) {
    Json jb = Json::object();
    jb["name"] = b.name;
    jb["ni"] = b.ni;
    jb["nj"] = b.nj;
    jb["nk"] = b.nk;
    blocks.push(jb);
  }
  j["blocks"] = blocks;
  j["min_volume"] = q.min_volume;
  j["max_volume"] = q.max_volume;
  j["max_skewness"] = q.max_skewness;
  j["max_aspect_ratio"] = q.max_aspect_ratio;
  j["interior_faces"] = (unsigned long)conn.interior_faces;
  j["wall_faces"] = (unsigned long)wall;
  j["farfield_faces"] = (unsigned long)far;
  j["symmetry_faces"] = (unsigned long)sym;
  return j;
}

} // namespace sdeu
