// Sub-commands whose solvers are not built yet: they refuse to run.
#include "cli/app.hpp"

namespace sdeu {
PetscErrorCode app_lfd(AppContext &ctx) { SETERRQ(ctx.comm, PETSC_ERR_SUP, "sdeu lfd is not available in this build"); }
PetscErrorCode app_unsteady(AppContext &ctx) { SETERRQ(ctx.comm, PETSC_ERR_SUP, "sdeu unsteady is not available in this build"); }
PetscErrorCode app_summary(AppContext &ctx) { SETERRQ(ctx.comm, PETSC_ERR_SUP, "sdeu run summary is not available in this build"); }
} // namespace sdeu
