// The last stage of `sdeu run`: figures and the one-page summary, made by
// the scripts in scripts/ from the JSON and CSV files alone.
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "cli/app_common.hpp"

namespace sdeu {

PetscErrorCode app_summary(AppContext &ctx) {
  PetscFunctionBeginUser;
  PetscCall(check_options_used(ctx, nullptr));
  const std::string dir = ctx.output_dir;
  for (const char *script : {"summary.py", "plot_results.py"}) {
    const std::string cmd = std::string("python3 '") + SDEU_SCRIPTS_DIR + "/" + script + "' '" + dir + "'";
    const int rc = std::system(cmd.c_str());
    PetscCheck(rc == 0, ctx.comm, PETSC_ERR_LIB, "%s failed (exit %d) on %s", script, WEXITSTATUS(rc), dir.c_str());
  }
  PetscFunctionReturn(0);
}

} // namespace sdeu
