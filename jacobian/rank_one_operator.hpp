// The Newton operator with the far-field vortex: A + u wᵀ as a PETSc shell
// matrix, A the assembled sparse Jacobian (+ V/Δt) and u wᵀ the vortex's
// rank-one coupling (vortex_coupling.hpp). The Krylov method iterates on the
// exact operator; the preconditioner is built from A (or another assembled
// matrix), which the rank-one term would fill densely.
#pragma once

#include <petscmat.h>

#include "jacobian/vortex_coupling.hpp"

namespace sdeu {

// S applies A x + u (wᵀx); A is referenced, not copied (its values may change
// between products, e.g. at every Newton step).
PetscErrorCode create_rank_one_operator(Mat A, Mat *S);
// Sets u and w (local sizes of A's rows).
PetscErrorCode set_rank_one(Mat S, const RankOneTerm &t);

} // namespace sdeu
