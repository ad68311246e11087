#include "jacobian/rank_one_operator.hpp"

namespace sdeu {

namespace {
struct RankOneContext {
  Mat A;
  Vec u, w;
};

PetscErrorCode rank_one_mult(Mat S, Vec x, Vec y) {
  RankOneContext *c;
  PetscScalar wx;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(S, &c));
  PetscCall(MatMult(c->A, x, y));
  PetscCall(VecDot(x, c->w, &wx)); // wᴴx = wᵀx for the real w
  PetscCall(VecAXPY(y, wx, c->u));
  PetscFunctionReturn(0);
}

PetscErrorCode rank_one_destroy(Mat S) {
  RankOneContext *c;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(S, &c));
  PetscCall(VecDestroy(&c->u));
  PetscCall(VecDestroy(&c->w));
  PetscCall(MatDestroy(&c->A));
  delete c;
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode create_rank_one_operator(Mat A, Mat *S) {
  PetscInt m, n, M, N;
  PetscFunctionBeginUser;
  auto *c = new RankOneContext{A, nullptr, nullptr};
  PetscCall(PetscObjectReference((PetscObject)A));
  PetscCall(MatCreateVecs(A, &c->w, &c->u));
  PetscCall(VecSet(c->u, 0.0));
  PetscCall(VecSet(c->w, 0.0));
  PetscCall(MatGetLocalSize(A, &m, &n));
  PetscCall(MatGetSize(A, &M, &N));
  PetscCall(MatCreateShell(PetscObjectComm((PetscObject)A), m, n, M, N, c, S));
  PetscCall(MatShellSetOperation(*S, MATOP_MULT, (void (*)(void))rank_one_mult));
  PetscCall(MatShellSetOperation(*S, MATOP_DESTROY, (void (*)(void))rank_one_destroy));
  PetscFunctionReturn(0);
}

PetscErrorCode set_rank_one(Mat S, const RankOneTerm &t) {
  RankOneContext *c;
  PetscInt n;
  PetscScalar *u, *w;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(S, &c));
  PetscCall(VecGetLocalSize(c->u, &n));
  PetscCheck(t.u.size() == std::size_t(n) && t.w.size() == std::size_t(n), PetscObjectComm((PetscObject)S),
             PETSC_ERR_ARG_SIZ, "rank-one term of sizes %zu, %zu for an operator of %d rows", t.u.size(), t.w.size(),
             int(n));
  PetscCall(VecGetArray(c->u, &u));
  PetscCall(VecGetArray(c->w, &w));
  for (PetscInt i = 0; i < n; ++i) u[i] = t.u[i], w[i] = t.w[i];
  PetscCall(VecRestoreArray(c->u, &u));
  PetscCall(VecRestoreArray(c->w, &w));
  PetscFunctionReturn(0);
}

} // namespace sdeu
