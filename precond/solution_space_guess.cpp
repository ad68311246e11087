#include "precond/solution_space_guess.hpp"

#include <algorithm>
#include <cmath>

namespace sdeu {

SolutionSpaceGuess::~SolutionSpaceGuess() {
  for (auto *v : {&X_, &JX_, &W_})
    for (Vec &x : *v) VecDestroy(&x);
}

PetscErrorCode SolutionSpaceGuess::setup(Mat J, Vec iV, int capacity) {
  PetscFunctionBeginUser;
  PetscCheck(capacity >= 0, PetscObjectComm((PetscObject)J), PETSC_ERR_ARG_OUTOFRANGE,
             "guess basis size %d is negative", capacity);
  J_ = J;
  iV_ = iV;
  capacity_ = capacity;
  PetscFunctionReturn(0);
}

PetscErrorCode SolutionSpaceGuess::add(Vec x) {
  PetscFunctionBeginUser;
  if (capacity_ == 0) PetscFunctionReturn(0);
  Vec keep, jx;
  if (int(X_.size()) >= capacity_ && !qr_valid_) { // recycle the oldest pair
    keep = X_.front(), jx = JX_.front();
    X_.erase(X_.begin()), JX_.erase(JX_.begin());
  } else { // a new column (beyond capacity only while the QR of this frequency is kept)
    PetscCall(VecDuplicate(x, &keep));
    PetscCall(VecDuplicate(x, &jx));
    Vec w;
    PetscCall(VecDuplicate(x, &w));
    W_.push_back(w);
  }
  PetscCall(VecCopy(x, keep));
  PetscCall(MatMult(J_, keep, jx));
  X_.push_back(keep);
  JX_.push_back(jx);
  if (qr_valid_) PetscCall(append_column(X_.size() - 1));
  PetscFunctionReturn(0);
}

// Column j: w = A(ω) x_j = J x_j + iω V x_j, orthogonalized against Q by
// classical Gram–Schmidt with one reorthogonalization; a column (nearly) in
// the span of the earlier ones is dropped.
PetscErrorCode SolutionSpaceGuess::append_column(std::size_t j) {
  PetscFunctionBeginUser;
  Vec w = W_[j];
  PetscCall(VecPointwiseMult(w, iV_, X_[j]));
  PetscCall(VecAYPX(w, PetscScalar(qr_omega_, -qr_rho_), JX_[j])); // iV (ω − iρ) = (ρ + iω) V
  PetscReal n0, nj;
  PetscCall(VecNorm(w, NORM_2, &n0));
  const int k = int(Q_.size());
  std::vector<PetscScalar> r(k + 1, 0.0), h(k);
  for (int pass = 0; pass < 2 && k > 0; ++pass) {
    PetscCall(VecMDot(w, k, Q_.data(), h.data()));
    for (int i = 0; i < k; ++i) r[i] += h[i], h[i] = -h[i];
    PetscCall(VecMAXPY(w, k, h.data(), Q_.data()));
  }
  PetscCall(VecNorm(w, NORM_2, &nj));
  if (!(n0 > 0.0) || nj < 1e-10 * n0) PetscFunctionReturn(0);
  PetscCall(VecScale(w, 1.0 / nj));
  r[k] = nj;
  Q_.push_back(w);
  Xq_.push_back(X_[j]);
  R_.push_back(std::move(r));
  PetscFunctionReturn(0);
}

// The QR of A(ω)X afresh, the basis first trimmed to `capacity` (the oldest
// solutions dropped).
PetscErrorCode SolutionSpaceGuess::factor(double omega, double rho) {
  PetscFunctionBeginUser;
  while (int(X_.size()) > capacity_) {
    PetscCall(VecDestroy(&X_.front()));
    PetscCall(VecDestroy(&JX_.front()));
    PetscCall(VecDestroy(&W_.back()));
    X_.erase(X_.begin()), JX_.erase(JX_.begin()), W_.pop_back();
  }
  Q_.clear(), Xq_.clear(), R_.clear();
  qr_omega_ = omega, qr_rho_ = rho;
  for (std::size_t j = 0; j < X_.size(); ++j) PetscCall(append_column(j));
  qr_valid_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode SolutionSpaceGuess::guess(double omega, Vec b, Vec x, double *relative_residual, double rho) {
  PetscFunctionBeginUser;
  PetscCall(VecSet(x, 0.0));
  *relative_residual = 1.0;
  if (X_.empty()) PetscFunctionReturn(0);
  if (!qr_valid_ || omega != qr_omega_ || rho != qr_rho_) PetscCall(factor(omega, rho));
  const int k = int(Q_.size());
  if (k == 0) PetscFunctionReturn(0);

  // y = R⁻¹ Qᴴ b
  std::vector<PetscScalar> c(k), y(k);
  PetscCall(VecMDot(b, k, Q_.data(), c.data()));
  for (int i = k - 1; i >= 0; --i) {
    PetscScalar s = c[i];
    for (int l = i + 1; l < k; ++l) s -= R_[l][i] * y[l];
    y[i] = s / R_[i][i];
  }
  PetscCall(VecMAXPY(x, k, y.data(), Xq_.data()));

  // ‖b − A x0‖² = ‖b‖² − ‖Qᴴ b‖² (the part of b outside the span)
  PetscReal nb;
  PetscCall(VecNorm(b, NORM_2, &nb));
  double cc = 0.0;
  for (int i = 0; i < k; ++i) cc += PetscRealPart(c[i] * PetscConj(c[i]));
  *relative_residual = nb > 0.0 ? std::sqrt(std::max(0.0, double(nb) * nb - cc)) / nb : 0.0;
  // below 1e-6 that difference has lost its digits (round-off of ‖b‖² is
  // 1e-16 of it): then b − Q Qᴴ b itself, one more pass over the columns
  if (nb > 0.0 && *relative_residual < 1e-6) {
    Vec w;
    PetscCall(VecDuplicate(b, &w));
    PetscCall(VecCopy(b, w));
    for (int i = 0; i < k; ++i) c[i] = -c[i];
    PetscCall(VecMAXPY(w, k, c.data(), Q_.data()));
    PetscReal nr;
    PetscCall(VecNorm(w, NORM_2, &nr));
    PetscCall(VecDestroy(&w));
    *relative_residual = nr / nb;
  }
  PetscFunctionReturn(0);
}

} // namespace sdeu
