#include "precond/solution_space_guess.hpp"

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
  if (int(X_.size()) == capacity_) { // recycle the oldest pair
    keep = X_.front(), jx = JX_.front();
    X_.erase(X_.begin()), JX_.erase(JX_.begin());
  } else {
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
  PetscFunctionReturn(0);
}

PetscErrorCode SolutionSpaceGuess::guess(double omega, Vec b, Vec x, double *relative_residual) {
  PetscFunctionBeginUser;
  PetscCall(VecSet(x, 0.0));
  *relative_residual = 1.0;
  const int m = int(X_.size());
  if (m == 0) PetscFunctionReturn(0);

  // QR of A(ω)X by classical Gram–Schmidt with one reorthogonalization;
  // a column (nearly) in the span of the earlier ones is dropped.
  std::vector<Vec> Q, Xq;                         // kept orthonormal columns, their solutions
  std::vector<PetscScalar> R(std::size_t(m) * m); // R(i, j) = R[i*m + j], over kept columns
  std::vector<PetscScalar> h(m);
  for (int j = 0; j < m; ++j) {
    Vec w = W_[j];
    PetscCall(VecPointwiseMult(w, iV_, X_[j]));
    PetscCall(VecAYPX(w, PetscScalar(omega), JX_[j])); // w = J x_j + iω V x_j
    PetscReal n0, nj;
    PetscCall(VecNorm(w, NORM_2, &n0));
    const int k = int(Q.size());
    const int col = k;
    for (int i = 0; i < k; ++i) R[std::size_t(i) * m + col] = 0.0;
    for (int pass = 0; pass < 2 && k > 0; ++pass) {
      PetscCall(VecMDot(w, k, Q.data(), h.data()));
      for (int i = 0; i < k; ++i) R[std::size_t(i) * m + col] += h[i], h[i] = -h[i];
      PetscCall(VecMAXPY(w, k, h.data(), Q.data()));
    }
    PetscCall(VecNorm(w, NORM_2, &nj));
    if (!(n0 > 0.0) || nj < 1e-10 * n0) continue;
    PetscCall(VecScale(w, 1.0 / nj));
    R[std::size_t(col) * m + col] = nj;
    Q.push_back(w);
    Xq.push_back(X_[j]);
  }
  const int k = int(Q.size());
  if (k == 0) PetscFunctionReturn(0);

  // y = R⁻¹ Qᴴ b
  std::vector<PetscScalar> c(k), y(k);
  PetscCall(VecMDot(b, k, Q.data(), c.data()));
  for (int i = k - 1; i >= 0; --i) {
    PetscScalar s = c[i];
    for (int l = i + 1; l < k; ++l) s -= R[std::size_t(i) * m + l] * y[l];
    y[i] = s / R[std::size_t(i) * m + i];
  }
  PetscCall(VecMAXPY(x, k, y.data(), Xq.data()));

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
    PetscCall(VecMAXPY(w, k, c.data(), Q.data()));
    PetscReal nr;
    PetscCall(VecNorm(w, NORM_2, &nr));
    PetscCall(VecDestroy(&w));
    *relative_residual = nr / nb;
  }
  PetscFunctionReturn(0);
}

} // namespace sdeu
