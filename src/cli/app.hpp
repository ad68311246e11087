// The sub-commands as PETSc programs. An AppContext carries what every
// command needs (communicator, case name, output directory); each command
// reads its own options (prefixes -grid_, -steady_, -lfd_, -unsteady_) into
// small structs and passes them down by const reference.
#pragma once

#include <petscsys.h>

#include <string>

#include "cli/option_table.hpp"

namespace sdeu {

struct AppContext {
  MPI_Comm comm = PETSC_COMM_WORLD;
  std::string command;     // grid | steady | lfd | unsteady | flutter
  std::string case_file;   // positional options file ("" if none)
  std::string case_name;   // basename of the case file, or "default"
  std::string output_dir;  // -output_dir, default out/<case_name>
  std::string caller;      // -sdeu_caller: the command that runs this one as a stage (run, lfd, unsteady), or ""
  bool quiet = false;
  int argc = 0;            // the command's own arguments (after the case file),
  char **argv = nullptr;   // for re-running another stage with the same options
};

PetscErrorCode app_grid(AppContext &ctx);
PetscErrorCode app_steady(AppContext &ctx);
PetscErrorCode app_lfd(AppContext &ctx);
PetscErrorCode app_unsteady(AppContext &ctx);
PetscErrorCode app_flutter(AppContext &ctx);

// Every option given (case file or command line) must be one sdeu knows or a
// solver option of a known prefix that the solver has read; anything else is
// an error naming it, with the closest valid name. Called once after the
// command's options are read and its solver is set up (solver-prefixed
// options are skipped then: PETSc reads viewers and monitors only while
// solving), and once more at the end with `final` to check those.
// An option of sdeu's table given on the command line must belong to this
// command (or to the command running it as a stage, ctx.caller; lfd and
// unsteady also take the steady options, for the steady solve they run when
// the state is missing; grid takes the flow options, which describe the case
// as the grid options do). Otherwise an error names the sub-commands the
// option belongs to. A case file may hold options of every sub-command.
// Called before any work is done.
PetscErrorCode check_command_line(const AppContext &ctx);

PetscErrorCode check_options_used(const AppContext &ctx, const char *solver_prefix, bool final = false);

} // namespace sdeu
