// Assembly of ∂R/∂q (plus a per-cell diagonal term d_c·I, which is V/Δt for
// pseudo-transient continuation and i·k·V for the frequency domain, Eq. 12–13)
// into a PETSc matrix with NV×NV blocks: BAIJ by default, AIJ when a direct
// solver needs it or -<prefix>mat_type says so. Preallocated exactly from the
// MUSCL stencils; PETSc objects live on the communicator given.
#pragma once

#include <petscmat.h>

#include <vector>

#include "jacobian/flux_jacobian.hpp"
#include "jacobian/jacobian_csr.hpp"
#include "mesh/partition.hpp"

namespace sdeu {

// Creates the (unassembled, preallocated) matrix: BAIJ, or AIJ when the
// options ask for a direct solver package that takes AIJ only (UMFPACK, KLU,
// SuperLU, CHOLMOD); -<prefix>mat_type overrides either.
// `type`, if given, is used instead of the automatic choice.
// `numbering`, on more than one rank: conn is one rank's local connectivity
// (mesh/partition.hpp); the matrix (MPIBAIJ) gets the rows of the owned
// cells, preallocated exactly by their diagonal and off-diagonal couplings,
// and the local-to-global map of the local cells, through which the
// assembly below adds its blocks.
PetscErrorCode create_flow_matrix(MPI_Comm comm, const Connectivity &conn, int nv, const char *prefix, Mat *A,
                                  MatType type = nullptr, const LocalNumbering *numbering = nullptr);

// A = ∂R/∂q(q) + diag(d_c)·I. `diag` may be null (no diagonal term).
// On a matrix of create_flow_matrix with a numbering, the rows of local
// cells past the matrix's own rows (the ghosts) are left out.
template <int D>
PetscErrorCode assemble_flow_jacobian(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                      const double *q, const PetscScalar *diag, Mat A);

// The same A and, from the same pass over the faces, P = the Roe blocks of
// the face states on the first-order stencil (FaceJacobian::dP) + diag(d_c)·I:
// the steady preconditioning matrix of -steady_jacobian face_states, which
// costs no second Jacobian pass (the first-order matrix needs one, at the
// cell states). P from create_flow_matrix like A. On more than one rank
// (MPIBAIJ) P takes a second pass, through MatSetValuesBlocked.
template <int D>
PetscErrorCode assemble_flow_jacobian_and_face_state_pc(const Connectivity &conn, const Scheme<D> &s,
                                                        const Geometry<double> &g, const double *q,
                                                        const PetscScalar *diag, Mat A, Mat P);

// A = J + diag(d_c)·I as a PETSc matrix of the same pattern (type chosen as
// in create_flow_matrix), J from the real block CSR; `diag` may be null.
// `numbering`, on more than one rank: J holds the owned rows of a rank's
// part (leading_rows in jacobian_csr.hpp), columns in local cell ids; A is
// the distributed matrix (MPIBAIJ), its rows set through the local-to-global map.
PetscErrorCode flow_matrix_from_csr(MPI_Comm comm, const BlockCsr &J, const PetscScalar *diag, const char *prefix,
                                    Mat *A, MatType type = nullptr, const LocalNumbering *numbering = nullptr);

} // namespace sdeu
