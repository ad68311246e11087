// Initial guesses for the solves of a sweep, from the solutions already found.
//
// Every solution x_s of the sweep (any mode, any frequency) is kept together
// with J x_s. Because the SDEu operator is affine in the frequency,
//
//   A(ω) = ∂R/∂q + iω V   ⇒   A(ω) x_s = J x_s + iω V x_s,
//
// the images of the stored solutions at a new frequency cost no matrix
// product, and the minimal-residual combination
//
//   x0 = X y,   y = argmin ‖b − A(ω) X y‖₂
//
// follows from a QR factorization (classical Gram–Schmidt, twice) of the
// n × m matrix A(ω) X, m ≤ capacity. The response to one mode is a smooth
// function of ω, and the responses to the other modes at the same frequency
// share its slowly converging global components (the acoustic and wake
// modes that ILU does not capture), so the Krylov method starts well below ‖b‖.
//
// The QR is kept while the frequency stays: the next mode at the same ω
// appends the solution just found as one more column (one Gram–Schmidt
// step) instead of factoring again; the basis may then hold a few more than
// `capacity` solutions until the frequency changes.
//
// The guess changes only the starting point: the solve still ends at the
// same true-residual tolerance, so the results do not depend on it beyond
// that tolerance.
#pragma once

#include <petscmat.h>

#include <vector>

namespace sdeu {

class SolutionSpaceGuess {
public:
  SolutionSpaceGuess() = default;
  SolutionSpaceGuess(const SolutionSpaceGuess &) = delete;
  SolutionSpaceGuess &operator=(const SolutionSpaceGuess &) = delete;
  ~SolutionSpaceGuess();

  // J: ∂R/∂q (referenced, not copied); iV: i·V on the diagonal; capacity: the
  // most recent solutions kept (0: no guesses).
  PetscErrorCode setup(Mat J, Vec iV, int capacity);
  int size() const { return int(X_.size()); }

  // x = X y as above (x = 0 when nothing is stored); *relative_residual =
  // ‖b − A(ω) x‖/‖b‖ of that guess.
  // At a complex shift rho + iω (A = J + (rho + iω)V) the images are
  // J x_s + (rho + iω) V x_s, as cheap.
  PetscErrorCode guess(double omega, Vec b, Vec x, double *relative_residual, double rho = 0.0);

  // Keeps x (and J x); the oldest solution is dropped when full.
  PetscErrorCode add(Vec x);

private:
  Mat J_ = nullptr;
  Vec iV_ = nullptr;
  int capacity_ = 0;
  std::vector<Vec> X_, JX_, W_; // solutions, J times them, work columns of A(ω)X
  // the QR of A(ω)X at qr_omega_: orthonormal columns Q (some of W_), their
  // solutions, R column by column
  bool qr_valid_ = false;
  double qr_omega_ = 0.0, qr_rho_ = 0.0;
  std::vector<Vec> Q_, Xq_;
  std::vector<std::vector<PetscScalar>> R_;
  PetscErrorCode factor(double omega, double rho);
  PetscErrorCode append_column(std::size_t j); // column j of X_ onto the QR
};

} // namespace sdeu
