// The last stage of `sdeu run`: figures and the one-page summary, made by
// scripts/run_report.py (summary.py, then plot_results.py, in one python
// process) from the JSON and CSV files alone.
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "cli/app_common.hpp"

namespace sdeu {

PetscErrorCode app_summary(AppContext &ctx) {
  PetscFunctionBeginUser;
  PetscCall(check_options_used(ctx, nullptr));
  const std::string dir = ctx.output_dir;
  // SDEU_PYTHON: chosen when configured (CMakeLists.txt), an interpreter with matplotlib
  const std::string cmd = std::string("'") + SDEU_PYTHON + "' '" + SDEU_SCRIPTS_DIR + "/run_report.py' '" + dir + "'";
  // under mpirun (sdeu run on N ranks) rank 0 alone writes the report; the
  // others learn its exit status
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  int rc = rank == 0 ? std::system(cmd.c_str()) : 0;
  PetscCallMPI(MPI_Bcast(&rc, 1, MPI_INT, 0, ctx.comm));
  PetscCheck(rc == 0, ctx.comm, PETSC_ERR_LIB, "run_report.py failed (exit %d) on %s", WEXITSTATUS(rc), dir.c_str());
  PetscFunctionReturn(0);
}

} // namespace sdeu
