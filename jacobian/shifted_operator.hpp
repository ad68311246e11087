// The frequency-domain operator A(ω) = ∂R/∂q + iωV (Eq. 12–13 in discrete
// form) applied with ∂R/∂q stored in real arithmetic.
//
// ∂R/∂q of the mean flow is real; only the shift iωV is imaginary. The
// complex PETSc build would store the Jacobian as complex numbers, twice the
// bytes, and every Krylov iteration streams the whole matrix once: this
// operator keeps the NV×NV blocks as doubles (jacobian_csr.hpp) and applies
//   y = J x + iω V x,    x, y complex,
// in one pass (each real block multiplies the real and the imaginary part of
// its column block), so a matrix product reads half the memory (or, with
// the single-precision operator, as float: a quarter; J in double then kept,
// or let go for float plus residue: set_single_precision). The assembled
// complex matrix is still what a factorization (ILU, LU) needs; it is the
// preconditioning matrix, not the operator.
#pragma once

#include <petscmat.h>

#include <memory>
#include <vector>

#include "jacobian/block_product.hpp"
#include "jacobian/jacobian_csr.hpp"
#include "parallel/halo.hpp"
#include "jacobian/vortex_coupling.hpp"

namespace sdeu {

class ShiftedOperator {
public:
  ShiftedOperator() = default;
  ShiftedOperator(const ShiftedOperator &) = delete;
  ShiftedOperator &operator=(const ShiftedOperator &) = delete;
  ~ShiftedOperator();

  // J: ∂R/∂q (kept, in double until set_single_precision lets it go); volume: V per cell. The rows are the cells of this
  // process. One process: columns index the same cells. `halo`, on more
  // than one rank (parallel/halo.hpp): J holds the rank's owned rows
  // (leading_rows), its columns index the local cells, owned then ghosts;
  // every product exchanges the ghosts of x first.
  // `rank_one`: the far-field vortex's u wᵀ (vortex_coupling.hpp), part of
  // ∂R/∂q but not of the sparse J; empty: none. On more than one rank its
  // owned rows (owned_rank_one), wᵀx summed over the ranks.
  PetscErrorCode setup(MPI_Comm comm, BlockCsr J, const std::vector<double> &volume, RankOneTerm rank_one = {},
                       std::shared_ptr<const Halo> halo = {});
  void set_frequency(double omega) { omega_ = omega, rho_ = 0.0; }
  // a complex Laplace variable s = rho + i omega: A(s) = ∂R/∂q + sV (the
  // flutter eigenproblem, solvers/lfd_laplace.hpp); rho = 0 is set_frequency
  void set_shift(double rho, double omega) { omega_ = omega, rho_ = rho; }
  double frequency() const { return omega_; }
  double real_shift() const { return rho_; }

  // Shell matrices (owned here): A(ω) at the frequency set, and J = A(0).
  Mat shifted() const { return shifted_; }
  Mat jacobian() const { return jacobian_; }
  const BlockCsr &matrix() const { return J_; }

  // A(ω) on m vectors stacked one after another (every mode of a frequency,
  // solved together): an m·n shell matrix, destroyed by the caller.
  PetscErrorCode create_stacked(int m, Mat *A) const;

  // y = (J + (ρ + iσ)V) x, for x and y of 1 or m stacked vectors; with the
  // single-precision operator on, J's values as float unless `exact`
  PetscErrorCode apply(double sigma, Vec x, Vec y, double rho = 0.0, bool exact = false) const;

  // The shell matrices' products with J's values rounded to float
  // (-lfd_operator_precision single): a Krylov iteration streams J once or
  // twice per iteration, bound by memory bandwidth, and float halves its
  // bytes. The operator then differs from J by float rounding (6e-8
  // relative per entry), far below the solve tolerance (1e-5); `exact`
  // products (the true residual of every solution) use J in double, which
  // stays stored as well, or with `keep_double` false is let go: J is then
  // kept as float and its rounding's residue in bfloat16 (float_blocks with
  // residue, 6 bytes an entry instead of 12), `exact` products use hi + lo,
  // J to 2⁻³² relative per entry, and matrix() has the pattern only (its
  // values: single_values()). Turned off, J in double is restored from them
  // (hi + lo, J to 2⁻³²; for that moment 8 + 6 bytes an entry).
  void set_single_precision(bool on, bool keep_double = true);
  bool single_precision() const { return !val32_.empty(); }
  bool holds_double() const { return !J_.val.empty(); }
  const FloatBlocks &single_values() const { return val32_; }

private:
  BlockCsr J_;
  FloatBlocks val32_; // J as float (the single-precision operator), or empty
  RankOneTerm rank_one_;
  std::vector<double> volume_;
  double omega_ = 0.0, rho_ = 0.0;
  Mat shifted_ = nullptr, jacobian_ = nullptr;
  std::shared_ptr<const Halo> halo_;
  mutable std::vector<PetscScalar> xl_, ys_; // x, y on the local cells, ghosts included (more than one rank)
  mutable std::vector<PetscScalar> xs_;      // m stacked vectors interleaved by cell, for one exchange
  mutable std::shared_ptr<const Halo> stacked_halo_; // its halo (m·nv values per cell)
  mutable int stacked_halo_m_ = 0;
  PetscErrorCode create_shell(MPI_Comm comm, int m, bool shifted, Mat *A) const;
};

} // namespace sdeu
