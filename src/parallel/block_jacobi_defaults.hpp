// The per-rank defaults of block Jacobi on more than one rank, shared by the
// steady Newton and the time domain's inner solves.
#pragma once

#include <petscksp.h>

namespace sdeu {

// Block Jacobi on more than one rank: ILU(1) in the natural order on each
// rank's block (the one-rank default of both solvers), unless the options
// -<prefix>sub_pc_factor_levels / -<prefix>sub_pc_factor_mat_ordering_type
// say otherwise. Any other PC type: nothing. Call it once the sub-solvers
// exist (after the first PCSetUp) and before their first factorization (in
// KSPSolve). prefix: "steady_", "unsteady_".
PetscErrorCode block_jacobi_sub_defaults(PC pc, const char *prefix);

} // namespace sdeu
