#include "cli/app.hpp"
namespace sdeu {
PetscErrorCode app_unsteady(AppContext &ctx) { SETERRQ(ctx.comm, PETSC_ERR_SUP, "sdeu unsteady: not built yet"); }
PetscErrorCode app_summary(AppContext &ctx) { SETERRQ(ctx.comm, PETSC_ERR_SUP, "sdeu run: summary not built yet"); }
}
