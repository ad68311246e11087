#include "jacobian/shifted_operator.hpp"

#include <algorithm>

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
  PetscCall(c->op->apply(c->shifted ? c->op->frequency() : 0.0, x, y));
  PetscFunctionReturn(0);
}

PetscErrorCode shell_destroy(Mat A) {
  ShellContext *c;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(A, &c));
  delete c;
  PetscFunctionReturn(0);
}

// y_b = Σ_c J_bc x_c + iσ V_b x_b for every block row b; x, y interleaved (re, im)
template <int NV>
void mult_blocks(std::size_t nb, const int *row, const int *col, const double *val, const double *vol,
                 double sigma, const double *x, double *y, int nv_runtime = NV) {
  const int nv = NV > 0 ? NV : nv_runtime;
  double yr[8], yi[8];
  for (std::size_t b = 0; b < nb; ++b) {
    for (int m = 0; m < nv; ++m) yr[m] = yi[m] = 0.0;
    for (int k = row[b]; k < row[b + 1]; ++k) {
      const double *a = val + std::size_t(k) * nv * nv;
      const double *xc = x + 2 * std::size_t(col[k]) * nv;
      for (int m = 0; m < nv; ++m)
        for (int n = 0; n < nv; ++n) {
          yr[m] += a[m * nv + n] * xc[2 * n];
          yi[m] += a[m * nv + n] * xc[2 * n + 1];
        }
    }
    const double w = sigma * vol[b];
    const double *xb = x + 2 * b * nv;
    double *yb = y + 2 * b * nv;
    for (int m = 0; m < nv; ++m) {
      yb[2 * m] = yr[m] - w * xb[2 * m + 1];
      yb[2 * m + 1] = yi[m] + w * xb[2 * m];
    }
  }
}

} // namespace

ShiftedOperator::~ShiftedOperator() {
  MatDestroy(&shifted_);
  MatDestroy(&jacobian_);
}

PetscErrorCode ShiftedOperator::setup(MPI_Comm comm, BlockCsr J, const std::vector<double> &volume) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(size == 1, comm, PETSC_ERR_SUP,
             "the frequency-domain operator runs on one process (%d given): the face loops are not distributed yet",
             int(size));
  PetscCheck(J.nv >= 1 && J.nv <= 8, comm, PETSC_ERR_ARG_OUTOFRANGE, "block size %d is not in 1..8", J.nv);
  PetscCheck(J.rows() == volume.size(), comm, PETSC_ERR_ARG_SIZ, "operator with %zu block rows for %zu cells",
             J.rows(), volume.size());
  J_ = std::move(J);
  volume_ = volume;
  const PetscInt n = PetscInt(volume_.size()) * J_.nv;
  for (Mat *M : {&shifted_, &jacobian_}) {
    auto *ctx = new ShellContext{this, M == &shifted_};
    PetscCall(MatCreateShell(comm, n, n, PETSC_DETERMINE, PETSC_DETERMINE, ctx, M));
    PetscCall(MatShellSetOperation(*M, MATOP_MULT, (void (*)(void))shell_mult));
    PetscCall(MatShellSetOperation(*M, MATOP_DESTROY, (void (*)(void))shell_destroy));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode ShiftedOperator::apply(double sigma, Vec x, Vec y) const {
  PetscFunctionBeginUser;
  const PetscScalar *xx;
  PetscScalar *yy;
  PetscCall(VecGetArrayRead(x, &xx));
  PetscCall(VecGetArrayWrite(y, &yy));
  // PetscScalar (std::complex<double>) is laid out as two doubles (re, im)
  const double *xd = reinterpret_cast<const double *>(xx);
  double *yd = reinterpret_cast<double *>(yy);
  const std::size_t nb = volume_.size();
  const int *row = J_.row.data(), *col = J_.col.data();
  const double *val = J_.val.data(), *vol = volume_.data();
  switch (J_.nv) {
  case 4: mult_blocks<4>(nb, row, col, val, vol, sigma, xd, yd); break;
  case 5: mult_blocks<5>(nb, row, col, val, vol, sigma, xd, yd); break;
  default: mult_blocks<0>(nb, row, col, val, vol, sigma, xd, yd, J_.nv);
  }
  PetscCall(VecRestoreArrayRead(x, &xx));
  PetscCall(VecRestoreArrayWrite(y, &yy));
  // 4 real flops per real block entry (re and im); PETSc counts complex
  // operations and multiplies by 4 in the complex build
  PetscCall(PetscLogFlops(double(J_.val.size()) + double(volume_.size() * J_.nv)));
  PetscFunctionReturn(0);
}

} // namespace sdeu
