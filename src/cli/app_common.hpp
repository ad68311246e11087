// Pieces every sub-command shares: reading the grid and flow options, making
// the grid, turning C++ exceptions from the PETSc-free core into PETSc errors.
#pragma once

#include <petscsys.h>

#include <string>

#include "cli/app.hpp"
#include "io/json.hpp"
#include "io/state_file.hpp"
#include "mesh/grid_factory.hpp"
#include "physics/flow_conditions.hpp"
#include "solvers/flutter_model.hpp"

namespace sdeu {

// Runs f(); a std::exception becomes a PETSc user-input error with its message.
template <class F> PetscErrorCode guarded(MPI_Comm comm, F &&f) {
  try {
    f();
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", e.what());
  }
  return 0;
}

PetscErrorCode read_grid_spec(GridSpec *spec);
PetscErrorCode read_flow_spec(FlowSpec *spec);
// The typical section of -flutter_a, -flutter_xalpha, -flutter_ralpha2,
// -flutter_omega_ratio, -flutter_mu, -flutter_damping (flutter, and the
// aeroelastic time domain of unsteady), checked (check_typical_section).
PetscErrorCode read_typical_section(TypicalSection *s);
// The grid of the -grid_ options: generated, or read from OUTPUT_DIR/grid.cache
// when that holds the grid of the same options (io/grid_cache.hpp;
// -grid_cache false: always generated), or read from -grid_file. Logged as
// the event GridMake.
PetscErrorCode make_case_grid(const AppContext &ctx, Grid *grid);
// Application log events (grid, output) beside the solvers' own, so that
// -log_view shows where the whole process spends its time; registered on
// first use.
PetscErrorCode app_event(const char *name, PetscLogEvent *event);
PetscErrorCode app_event_log(const char *name, bool begin);
inline PetscErrorCode app_event_begin(const char *name) { return app_event_log(name, true); }
inline PetscErrorCode app_event_end(const char *name) { return app_event_log(name, false); }
// Creates the output directory and checks that it is writable; every
// sub-command calls it before any solve, so a bad -output_dir costs seconds.
PetscErrorCode prepare_output(const AppContext &ctx);

// The header a steady state of this grid and flow carries (written by steady,
// expected by lfd and unsteady).
StateHeader state_header(int dim, std::size_t cells, const Grid &grid, const FlowSpec &flow);
// Reads <output_dir>/steady.state for a solve that starts from it (lfd
// linearizes about it, unsteady marches from it) and refuses a state of
// another grid, flow or scheme, naming the field and both values.
PetscErrorCode read_matching_state(const AppContext &ctx, const Grid &grid, const FlowSpec &flow, int dim,
                                   std::size_t cells, std::vector<double> *q);
// Runs `sdeu-real steady` with this command's arguments when the state file
// is missing (lfd and unsteady; -lfd_steady_command false: an error instead):
// on more than one MPI process as a spawned job of as many processes
// (parallel/spawned_stage.hpp), on one a child process.
PetscErrorCode ensure_steady_state(const AppContext &ctx);
PetscErrorCode write_json(const AppContext &ctx, const std::string &file, const Json &j);
// The -lfd_ options (app_lfd.cpp, complex build): sdeu lfd and the Schur
// stage of sdeu flutter (flutter_schur_stage.hpp)
struct LfdOptions;
PetscErrorCode read_lfd_options(LfdOptions *o, bool quiet);
Json grid_summary(const Grid &grid);

} // namespace sdeu
