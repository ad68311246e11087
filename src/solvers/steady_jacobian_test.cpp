// -steady_snes_test_jacobian: PETSc's own check of the assembled Jacobian.
// The Newton loop is sdeu's (steady_solver.cpp), so an SNES is built here
// only to hand PETSc the residual and the Jacobian at the current state;
// SNESComputeJacobian then runs SNESTestJacobian (finite differences of the
// residual against the assembled matrix) and prints ‖J − J_fd‖/‖J‖. With
// the far-field vortex the matrix carries its rank-one term too.
#include "solvers/steady_solver.hpp"

#include "jacobian/vortex_coupling.hpp"

#include <petscdmshell.h>
#include <petscsnes.h>

namespace sdeu {

namespace {

template <int D> struct SnesContext {
  const FlowProblem<D> *p;
};

template <int D> PetscErrorCode snes_residual(SNES, Vec x, Vec f, void *ctx) {
  const FlowProblem<D> &p = *static_cast<SnesContext<D> *>(ctx)->p;
  const PetscScalar *xx;
  PetscScalar *ff;
  PetscFunctionBeginUser;
  std::vector<double> q(p.unknowns()), R(p.unknowns());
  PetscCall(VecGetArrayRead(x, &xx));
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = PetscRealPart(xx[i]);
  PetscCall(VecRestoreArrayRead(x, &xx));
  residual<D>(p.conn, p.scheme, p.geom, q.data(), R.data());
  PetscCall(VecGetArray(f, &ff));
  for (std::size_t i = 0; i < R.size(); ++i) ff[i] = R[i];
  PetscCall(VecRestoreArray(f, &ff));
  PetscFunctionReturn(0);
}

template <int D> PetscErrorCode snes_jacobian(SNES, Vec x, Mat J, Mat, void *ctx) {
  const FlowProblem<D> &p = *static_cast<SnesContext<D> *>(ctx)->p;
  const PetscScalar *xx;
  PetscFunctionBeginUser;
  std::vector<double> q(p.unknowns());
  PetscCall(VecGetArrayRead(x, &xx));
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = PetscRealPart(xx[i]);
  PetscCall(VecRestoreArrayRead(x, &xx));
  PetscCall(assemble_flow_jacobian<D>(p.conn, p.scheme, p.geom, q.data(), nullptr, J));
  // the far-field vortex's rank-one term u wᵀ (vortex_coupling.hpp), which
  // the solvers apply in the operator's product: entered densely here, so
  // that PETSc compares the whole exact Jacobian
  const RankOneTerm t = vortex_coupling<D>(p.conn, p.scheme, p.geom, q.data());
  if (!t.empty()) {
    std::vector<PetscInt> rows, cols;
    for (std::size_t i = 0; i < t.u.size(); ++i) {
      if (t.u[i] != 0.0) rows.push_back(PetscInt(i));
      if (t.w[i] != 0.0) cols.push_back(PetscInt(i));
    }
    std::vector<PetscScalar> v(rows.size() * cols.size());
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (std::size_t c = 0; c < cols.size(); ++c) v[r * cols.size() + c] = t.u[rows[r]] * t.w[cols[c]];
    PetscCall(MatSetValues(J, PetscInt(rows.size()), rows.data(), PetscInt(cols.size()), cols.data(), v.data(),
                           ADD_VALUES));
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(0);
}

} // namespace

template <int D> PetscErrorCode test_steady_jacobian(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &q) {
  SNES snes;
  Mat J;
  Vec x, f;
  SnesContext<D> ctx{&p};
  PetscFunctionBeginUser;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(size == 1, comm, PETSC_ERR_SUP, "-steady_snes_test_jacobian runs on one process, not %d", int(size));
  PetscCall(create_flow_matrix(comm, p.conn, D + 2, "steady_", &J));
  // the far-field vortex fills far-field rows densely (snes_jacobian)
  if (p.scheme.vortex.on) PetscCall(MatSetOption(J, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  PetscCall(MatCreateVecs(J, &x, &f));
  PetscScalar *xx;
  PetscCall(VecGetArray(x, &xx));
  for (std::size_t i = 0; i < q.size(); ++i) xx[i] = q[i];
  PetscCall(VecRestoreArray(x, &xx));
  DM dm; // SNESTestJacobian makes its work vectors through a DM
  PetscCall(DMShellCreate(comm, &dm));
  PetscCall(DMShellSetGlobalVector(dm, x));
  PetscCall(SNESCreate(comm, &snes));
  PetscCall(SNESSetDM(snes, dm));
  PetscCall(SNESSetOptionsPrefix(snes, "steady_"));
  PetscCall(SNESSetFunction(snes, f, snes_residual<D>, &ctx));
  PetscCall(SNESSetJacobian(snes, J, J, snes_jacobian<D>, &ctx));
  PetscCall(SNESSetFromOptions(snes));
  PetscCall(SNESSetSolution(snes, x)); // the test differentiates about the SNES solution vector
  PetscCall(SNESComputeJacobian(snes, x, J, J));
  PetscCall(SNESDestroy(&snes));
  PetscCall(DMDestroy(&dm));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&f));
  PetscCall(MatDestroy(&J));
  PetscFunctionReturn(0);
}

template PetscErrorCode test_steady_jacobian<2>(MPI_Comm, const FlowProblem<2> &, const std::vector<double> &);
template PetscErrorCode test_steady_jacobian<3>(MPI_Comm, const FlowProblem<3> &, const std::vector<double> &);

} // namespace sdeu
