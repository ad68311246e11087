#include "jacobian/shifted_operator.hpp"

#include "simd/simd.hpp"

#include <algorithm>
#include <cstring>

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

// y_b = Σ_c J_bc x_c + iσ V_b x_b for every block row b and each of the m
// stacked vectors (`stride` doubles apart); x, y interleaved (re, im)
template <int NV>
void mult_blocks(std::size_t nb, const int *row, const int *col, const double *val, const double *vol,
                 double sigma, const double *x, double *y, int m, std::size_t stride, int nv_runtime = NV) {
  const int nv = NV > 0 ? NV : nv_runtime;
  double yr[8], yi[8];
  for (std::size_t b = 0; b < nb; ++b)
    for (int r = 0; r < m; ++r) {
      const double *xr_ = x + r * stride;
      for (int q = 0; q < nv; ++q) yr[q] = yi[q] = 0.0;
      for (int k = row[b]; k < row[b + 1]; ++k) {
        const double *a = val + std::size_t(k) * nv * nv;
        const double *xc = xr_ + 2 * std::size_t(col[k]) * nv;
        for (int q = 0; q < nv; ++q)
          for (int n = 0; n < nv; ++n) {
            yr[q] += a[n * nv + q] * xc[2 * n];
            yi[q] += a[n * nv + q] * xc[2 * n + 1];
          }
      }
      const double w = sigma * vol[b];
      const double *xb = xr_ + 2 * b * nv;
      double *yb = y + r * stride + 2 * b * nv;
      for (int q = 0; q < nv; ++q) {
        yb[2 * q] = yr[q] - w * xb[2 * q + 1];
        yb[2 * q + 1] = yi[q] + w * xb[2 * q];
      }
    }
}

// The 4×4 (2D) case with four-wide vectors over the rows of a block: the
// blocks are column-major (jacobian_csr.hpp), so column n of a block times
// the scalar x_n (re, im broadcast) is one vector product each; per block
// row the real and imaginary sums are interleaved into y once. NR stacked
// vectors at a time: each block is loaded once for all of them (the product
// is bound by the bytes of J streamed from memory).
template <int NR>
SDEU_INLINE void mult_rows4(std::size_t nb, const int *row, const int *col, const double *val, const double *vol,
                            double sigma, const double *x, double *y, std::size_t stride) {
  using simd::v4d;
  for (std::size_t b = 0; b < nb; ++b) {
    v4d yr[NR], yi[NR];
#pragma GCC unroll 4
    for (int r = 0; r < NR; ++r) yr[r] = v4d{0.0, 0.0, 0.0, 0.0}, yi[r] = yr[r];
    for (int k = row[b]; k < row[b + 1]; ++k) {
      const double *a = val + std::size_t(k) * 16;
      v4d an[4];
#pragma GCC unroll 4
      for (int n = 0; n < 4; ++n) an[n] = simd::load4(a + 4 * n);
#pragma GCC unroll 4
      for (int r = 0; r < NR; ++r) {
        const double *xc = x + r * stride + 8 * std::size_t(col[k]);
#pragma GCC unroll 4
        for (int n = 0; n < 4; ++n) {
          yr[r] += an[n] * xc[2 * n];
          yi[r] += an[n] * xc[2 * n + 1];
        }
      }
    }
    const double w = sigma * vol[b];
#pragma GCC unroll 4
    for (int r = 0; r < NR; ++r) {
      const double *xb = x + r * stride + 8 * b;
      double *yb = y + r * stride + 8 * b;
      for (int m = 0; m < 4; ++m) {
        yb[2 * m] = yr[r][m] - w * xb[2 * m + 1];
        yb[2 * m + 1] = yi[r][m] + w * xb[2 * m];
      }
    }
  }
}

// Compiled for x86-64-v3 (AVX2, FMA) and the baseline; the loader picks.
SDEU_MULTIVERSION void mult_blocks4(std::size_t nb, const int *row, const int *col, const double *val,
                                    const double *vol, double sigma, const double *x, double *y, int nrhs,
                                    std::size_t stride) {
  for (int r = 0; r < nrhs;) { // up to four stacked vectors per pass over J
    const double *xs = x + r * stride;
    double *ys = y + r * stride;
    switch (std::min(nrhs - r, 4)) {
    case 4: mult_rows4<4>(nb, row, col, val, vol, sigma, xs, ys, stride), r += 4; break;
    case 3: mult_rows4<3>(nb, row, col, val, vol, sigma, xs, ys, stride), r += 3; break;
    case 2: mult_rows4<2>(nb, row, col, val, vol, sigma, xs, ys, stride), r += 2; break;
    default: mult_rows4<1>(nb, row, col, val, vol, sigma, xs, ys, stride), r += 1;
    }
  }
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
  PetscInt len;
  PetscCall(VecGetLocalSize(x, &len));
  const int m = int(len / (PetscInt(nb) * J_.nv)); // stacked vectors
  const std::size_t stride = 2 * nb * J_.nv;      // doubles per vector
  const int *row = J_.row.data(), *col = J_.col.data();
  const double *val = J_.val.data(), *vol = volume_.data();
  switch (J_.nv) {
  case 4: mult_blocks4(nb, row, col, val, vol, sigma, xd, yd, m, stride); break;
  case 5: mult_blocks<5>(nb, row, col, val, vol, sigma, xd, yd, m, stride); break;
  default: mult_blocks<0>(nb, row, col, val, vol, sigma, xd, yd, m, stride, J_.nv);
  }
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
