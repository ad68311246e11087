#include "jacobian/shifted_operator.hpp"

#include "jacobian/block_product.hpp"

#include <algorithm>
#include <string>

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
                                      RankOneTerm rank_one, std::shared_ptr<const Halo> halo) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(size == 1 || halo, comm, PETSC_ERR_SUP,
             "the frequency-domain operator on %d processes needs the rank's part of the problem (its halo)", int(size));
  PetscCheck(!halo || halo->owned() == J.rows(), comm, PETSC_ERR_ARG_SIZ,
             "operator with %zu block rows for %zu owned cells", J.rows(), halo ? halo->owned() : 0);
  PetscCheck(J.nv >= 1 && J.nv <= 8, comm, PETSC_ERR_ARG_OUTOFRANGE, "block size %d is not in 1..8", J.nv);
  PetscCheck(J.rows() == volume.size(), comm, PETSC_ERR_ARG_SIZ, "operator with %zu block rows for %zu cells",
             J.rows(), volume.size());
  PetscCheck(rank_one.empty() || (rank_one.u.size() == J.rows() * J.nv && rank_one.w.size() == J.rows() * J.nv),
             comm, PETSC_ERR_ARG_SIZ, "rank-one term of sizes %zu, %zu for %zu unknowns", rank_one.u.size(),
             rank_one.w.size(), J.rows() * J.nv);
  J_ = std::move(J);
  rank_one_ = std::move(rank_one);
  volume_ = volume;
  halo_ = std::move(halo);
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

void ShiftedOperator::set_single_precision(bool on, bool keep_double) {
  if (!on) {
    if (!holds_double() && !val32_.empty()) restore_double(val32_, J_);
    val32_ = FloatBlocks();
    return;
  }
  if (!holds_double()) { // already float, J in double let go: nothing to make it from
    if (keep_double) restore_double(val32_, J_);
    return;
  }
  val32_ = float_blocks(J_, !keep_double);
  if (!keep_double) std::vector<double>().swap(J_.val); // its memory goes to the factors allocated next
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
  // J in float for the Krylov products (-lfd_operator_precision single), in
  // double for the true residual (exact), or as hi + lo once J in double was let go
  const bool single = !exact && !val32_.empty();
  std::string failed; // an exception does not cross PETSc's C frames: reported as an error
  const auto product = [&](double sig, const double *xin, double *yout, int mm, std::size_t str, double rh) {
    try {
      if (single) shifted_product(J_, val32_, volume_.data(), sig, xin, yout, mm, str, rh);
      else if (holds_double()) shifted_product(J_, volume_.data(), sig, xin, yout, mm, str, rh);
      else split_product(J_, val32_, volume_.data(), sig, xin, yout, mm, str, rh);
    } catch (const std::exception &e) {
      failed = e.what();
    }
  };
  if (!halo_) product(sigma, xd, yd, m, stride, rho);
  else if (m == 1) { // x's owned part, its ghosts from their owners, then the owned rows
    xl_.resize(halo_->numbering().cell_global.size() * J_.nv);
    std::copy(xx, xx + nb * J_.nv, xl_.begin());
    PetscCall(halo_->exchange_scalars(xl_.data()));
    product(sigma, reinterpret_cast<const double *>(xl_.data()), yd, 1, stride, rho);
  } else {
    // m stacked vectors: one ghost exchange for all of them (each exchange
    // is a message per neighbour, latency-bound), through a halo of m·nv
    // values per cell, the vectors interleaved cell by cell
    const std::size_t nv = std::size_t(J_.nv), nl = halo_->numbering().cell_global.size(), mm = std::size_t(m);
    if (stacked_halo_m_ != m) {
      PetscCall(Halo::create(halo_->comm(), m * J_.nv, halo_->global_cells(), halo_->numbering(), &stacked_halo_));
      stacked_halo_m_ = m;
    }
    xs_.resize(nl * mm * nv);
    for (std::size_t r = 0; r < mm; ++r)
      for (std::size_t c = 0; c < nb; ++c)
        for (std::size_t k = 0; k < nv; ++k) xs_[(c * mm + r) * nv + k] = xx[(r * nb + c) * nv + k];
    PetscCall(stacked_halo_->exchange_scalars(xs_.data()));
    xl_.resize(mm * nl * nv); // back to one vector after another, local cells each
    ys_.resize(mm * nl * nv);
    for (std::size_t r = 0; r < mm; ++r)
      for (std::size_t c = 0; c < nl; ++c)
        for (std::size_t k = 0; k < nv; ++k) xl_[(r * nl + c) * nv + k] = xs_[(c * mm + r) * nv + k];
    product(sigma, reinterpret_cast<const double *>(xl_.data()),
            reinterpret_cast<double *>(ys_.data()), m, 2 * nl * nv, rho);
    for (std::size_t r = 0; r < mm; ++r)
      std::copy(ys_.begin() + long(r * nl * nv), ys_.begin() + long((r * nl + nb) * nv), yy + r * nb * nv);
  }
  PetscCheck(failed.empty(), PetscObjectComm((PetscObject)x), PETSC_ERR_PLIB, "%s", failed.c_str());
  if (!rank_one_.empty()) { // y += u (wᵀx), x complex, u and w real
    std::vector<double> dot(2 * std::size_t(m), 0.0); // wᵀx per vector (re, im)
    const std::size_t n = rank_one_.w.size();
    for (int r = 0; r < m; ++r) {
      const double *xr = xd + r * stride;
      for (std::size_t i = 0; i < n; ++i) dot[2 * r] += rank_one_.w[i] * xr[2 * i], dot[2 * r + 1] += rank_one_.w[i] * xr[2 * i + 1];
    }
    if (halo_) PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, dot.data(), 2 * m, MPI_DOUBLE, MPI_SUM, halo_->comm()));
    for (int r = 0; r < m; ++r) {
      double *yr = yd + r * stride;
      for (std::size_t i = 0; i < n; ++i) yr[2 * i] += rank_one_.u[i] * dot[2 * r], yr[2 * i + 1] += rank_one_.u[i] * dot[2 * r + 1];
    }
  }
  PetscCall(VecRestoreArrayRead(x, &xx));
  PetscCall(VecRestoreArrayWrite(y, &yy));
  // 4 real flops per real block entry (re and im); PETSc counts complex
  // operations and multiplies by 4 in the complex build
  PetscCall(PetscLogFlops(m * (double(J_.col.size()) * J_.nv * J_.nv + double(volume_.size() * J_.nv))));
  PetscFunctionReturn(0);
}

} // namespace sdeu
