#include "jacobian/shifted_operator.hpp"

#include "jacobian/block_product.hpp"

namespace sdeu {

namespace {

struct ShellContext {
  const ShiftedOperator *op;
  bool shifted;
};


PetscErrorCode shell_mult(Mat A, Vec x, Vec y) {
  ShellContext *c;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(A, &c));
  if (c->shifted) PetscCall(c->op->apply(c->op->frequency(), x, y, c->op->real_shift()));
  else PetscCall(c->op->apply(0.0, x, y));
  PetscFunctionReturn(0);
}

PetscErrorCode shell_destroy(Mat A) {
  ShellContext *c;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(A, &c));
  delete c;
  PetscFunctionReturn(0);
}

} // namespace

ShiftedOperator::~ShiftedOperator() {
  MatDestroy(&shifted_);
  MatDestroy(&jacobian_);
}

PetscErrorCode ShiftedOperator::setup(MPI_Comm comm, BlockCsr J, const std::vector<double> &volume,
                                      RankOneTerm rank_one) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(size == 1, comm, PETSC_ERR_SUP,
             "the frequency-domain operator runs on one process (%d given): the face loops are not distributed yet",
             int(size));
  PetscCheck(J.nv >= 1 && J.nv <= 8, comm, PETSC_ERR_ARG_OUTOFRANGE, "block size %d is not in 1..8", J.nv);
  PetscCheck(J.rows() == volume.size(), comm, PETSC_ERR_ARG_SIZ, "operator with %zu block rows for %zu cells",
             J.rows(), volume.size());
  PetscCheck(rank_one.empty() || (rank_one.u.size() == J.rows() * J.nv && rank_one.w.size() == J.rows() * J.nv),
             comm, PETSC_ERR_ARG_SIZ, "rank-one term of sizes %zu, %zu for %zu unknowns", rank_one.u.size(),
             rank_one.w.size(), J.rows() * J.nv);
  J_ = std::move(J);
  rank_one_ = std::move(rank_one);
  volume_ = volume;
  PetscCall(create_shell(comm, 1, true, &shifted_));
  PetscCall(create_shell(comm, 1, false, &jacobian_));
  PetscFunctionReturn(0);
}

PetscErrorCode ShiftedOperator::create_shell(MPI_Comm comm, int m, bool shifted, Mat *A) const {
  PetscFunctionBeginUser;
  const PetscInt n = PetscInt(m) * PetscInt(volume_.size()) * J_.nv;
  auto *ctx = new ShellContext{this, shifted};
  PetscCall(MatCreateShell(comm, n, n, PETSC_DETERMINE, PETSC_DETERMINE, ctx, A));
  PetscCall(MatShellSetOperation(*A, MATOP_MULT, (void (*)(void))shell_mult));
  PetscCall(MatShellSetOperation(*A, MATOP_DESTROY, (void (*)(void))shell_destroy));
  PetscFunctionReturn(0);
}

PetscErrorCode ShiftedOperator::create_stacked(int m, Mat *A) const {
  PetscFunctionBeginUser;
  PetscCheck(m >= 1, PetscObjectComm((PetscObject)shifted_), PETSC_ERR_ARG_OUTOFRANGE, "%d stacked vectors", m);
  PetscCall(create_shell(PetscObjectComm((PetscObject)shifted_), m, true, A));
  PetscFunctionReturn(0);
}

void ShiftedOperator::set_single_precision(bool on) {
  val32_.clear();
  if (on) val32_.assign(J_.val.begin(), J_.val.end());
  val32_.shrink_to_fit();
}

PetscErrorCode ShiftedOperator::apply(double sigma, Vec x, Vec y, double rho, bool exact) const {
  PetscFunctionBeginUser;
  const PetscScalar *xx;
  PetscScalar *yy;
  PetscCall(VecGetArrayRead(x, &xx));
  PetscCall(VecGetArrayWrite(y, &yy));
  // PetscScalar (std::complex<double>) is laid out as two doubles (re, im)
  const double *xd = reinterpret_cast<const double *>(xx);
  double *yd = reinterpret_cast<double *>(yy);
  const std::size_t nb = volume_.size();
  PetscInt len;
  PetscCall(VecGetLocalSize(x, &len));
  const int m = int(len / (PetscInt(nb) * J_.nv)); // stacked vectors
  const std::size_t stride = 2 * nb * J_.nv;      // doubles per vector
  if (!exact && !val32_.empty()) shifted_product(J_, val32_.data(), volume_.data(), sigma, xd, yd, m, stride, rho);
  else shifted_product(J_, volume_.data(), sigma, xd, yd, m, stride, rho);
  if (!rank_one_.empty()) // y += u (wᵀx), x complex, u and w real
    for (int r = 0; r < m; ++r) {
      const double *xr = xd + r * stride;
      double *yr = yd + r * stride;
      double dre = 0.0, dim = 0.0;
      const std::size_t n = rank_one_.w.size();
      for (std::size_t i = 0; i < n; ++i) dre += rank_one_.w[i] * xr[2 * i], dim += rank_one_.w[i] * xr[2 * i + 1];
      for (std::size_t i = 0; i < n; ++i) yr[2 * i] += rank_one_.u[i] * dre, yr[2 * i + 1] += rank_one_.u[i] * dim;
    }
  PetscCall(VecRestoreArrayRead(x, &xx));
  PetscCall(VecRestoreArrayWrite(y, &yy));
  // 4 real flops per real block entry (re and im); PETSc counts complex
  // operations and multiplies by 4 in the complex build
  PetscCall(PetscLogFlops(m * (double(J_.val.size()) + double(volume_.size() * J_.nv))));
  PetscFunctionReturn(0);
}

} // namespace sdeu
