// -flutter_method schur in `sdeu flutter`: the flutter points of one Mach
// number refined on the coupled aeroelastic eigenproblem
// (solvers/flutter_schur.hpp) with the lfd operator at complex Laplace
// variables (solvers/lfd_laplace.hpp), started from the p-k points of the
// GAF table. Complex PETSc build.
#pragma once

#include "cli/app.hpp"
#include "solvers/flutter_report.hpp"

namespace sdeu {

// Reads the grid, flow and lfd options of this Mach number's stage from the
// options database (set by app_flutter) and the steady state in
// ctx.output_dir; replaces each p-k flutter point of out->result by the
// Schur one and records the iterations in out->schur.
PetscErrorCode schur_flutter_stage(AppContext &ctx, const FlutterStructure &s, FlutterMachResult *out);

} // namespace sdeu
