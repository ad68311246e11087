// Block ILU(k) of the frequency-domain preconditioning matrix
//
//   P(σ) = Jp + iσ V,   Jp real (∂R/∂q, or the first-order Jacobian),
//
// or Jp + (ρ + iσ) V at a complex Laplace variable (the flutter eigenproblem,
// solvers/lfd_laplace.hpp),
//
// with NV×NV blocks, stored in single precision (or bfloat16, or double);
// factored in double, except 5×5 blocks stored in single or bfloat16,
// factored in float.
//
// Why our own: in a Krylov iteration the triangular solves with the ILU
// factors are the largest cost. A preconditioner only has to be close to
// P⁻¹, not exact: factors stored as float or bfloat16 and applied in float
// arithmetic take half or a quarter of the bytes of double and twice the
// work per vector instruction, while the Krylov iteration, the operator and
// every vector stay in double, so the solution still meets the requested
// residual (checked as the true residual). The rounding of float arithmetic
// makes the preconditioner a slightly different operator at each
// application, so the Krylov method must be flexible (FGMRES, the lfd
// default, or fbcgs, which the C-grid case files use). Factorization runs in double, row by row (IKJ), rounding
// each finished row; the diagonal blocks are kept inverted. The fill pattern
// is the standard level-of-fill ILU(k) of the block graph, in the ordering
// the caller gives (PETSc's RCM, nested dissection, ...).
//
// PETSc-free; precond/frequency_sweep_solver.cpp wraps it as a PCSHELL.
#pragma once

#include <complex>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "jacobian/jacobian_csr.hpp"
#include "simd/storage.hpp"

namespace sdeu {

// How the factors are stored (computed in double, or in float for 5×5
// blocks stored in single or bfloat16: rounding far below the storage's):
// double (solves in double arithmetic: the same preconditioner as PETSc's
// ILU); single (float); or half, bfloat16 (float's exponent range, 8
// significant bits: 4e-3 relative, a preconditioner's perturbation well
// below ILU's own dropping, half the bytes of single). Single and half are
// applied in float arithmetic.
enum class IluStorage { Double, Single, Half };
// "double", "single", "half": the values of -lfd_ilu_precision
inline const char *ilu_storage_name(IluStorage s) {
  return s == IluStorage::Single ? "single" : s == IluStorage::Half ? "half" : "double";
}

class BlockIlu {
public:
  // Symbolic phase: fill pattern of ILU(levels) of the pattern of Jp in the
  // ordering `perm` (perm[new] = old block row; empty: natural order).
  void analyse(const BlockCsr &Jp, int levels, const std::vector<int> &perm, IluStorage storage = IluStorage::Single);

  // Numeric phase: factors of Jp + (ρ + iσ) diag(V) (Jp on the analysed
  // pattern; ρ = real_shift, 0 at a real frequency). Throws
  // std::runtime_error naming the block row when a pivot block is singular.
  void factor(const BlockCsr &Jp, const std::vector<double> &volume, double sigma, double real_shift = 0.0);
  // The same for the analysed pattern's matrix assembled from another one,
  // A: A's block k is added to the analysed entry lump[k] (the exact
  // Jacobian lumped onto the compact stencil: jacobian_csr.hpp compact_map).
  void factor(const BlockCsr &A, const std::vector<int> &lump, const std::vector<double> &volume, double sigma,
              double real_shift = 0.0);
  // Either of them with A's values as float, hi, and the bfloat16 residue
  // of its rounding, lo (or null), A.col.size()·nv² of each, in the layout of float_blocks
  // (jacobian/block_product.hpp), A's own val not read: the operator's J once
  // it let J in double go (ShiftedOperator::set_single_precision). `lump`
  // null: A on the analysed pattern. A 5×5 row summed in float (factors
  // stored in float or bfloat16) reads hi, J's float rounding, which is what
  // it read of J in double, so the factors are the same; rows summed in
  // double read hi + lo (J to 2⁻³²).
  void factor(const BlockCsr &A, const float *hi, const Bf16 *lo, const std::vector<int> *lump,
              const std::vector<double> &volume, double sigma, double real_shift = 0.0);
  // With σ = 0 the factors are real (those of Jp + ρV): 5×5 bfloat16 ones
  // are then kept as real blocks, 25 values instead of 50, and the solves
  // apply them to the real and imaginary parts of b at once, streaming half
  // the bytes with half the arithmetic (real_factors()). The frequency
  // sweep's real-shifted preconditioner (-lfd_ilu_real_below) factors
  // J + ωV so at 0 < ω ≤ its bound, ρ = 0 (frequency_sweep_solver.hpp).
  bool real_factors() const { return real_; }

  // x = (L U)⁻¹ b, both in the original ordering; x may not alias b.
  void solve(const std::complex<double> *b, std::complex<double> *x) const;
  // the same for nrhs right-hand sides at once (every mode of a frequency):
  // the factors are streamed from memory once for all of them
  void solve(const std::complex<double> *const *b, std::complex<double> *const *x, int nrhs) const;

  // Relaxed modified ILU (Axelsson): ω times the fill dropped from a row is
  // added to its diagonal block; ω = 0 is ILU(k), ω = 1 the modified ILU,
  // whose factors keep the block-row sums (L U c = P c for c the same in
  // every cell). Applies to the next factor().
  void set_relaxation(double omega) { relax_ = omega; }
  double relaxation() const { return relax_; }

  // Block dropping of the fill (τ = 0: none, ILU(k) as analysed): a fill
  // block of L or U whose Frobenius norm is below τ times that of its row's
  // diagonal block of P(ω) is dropped as the factorization reaches it (not
  // used in later updates), and the solves skip it: ILU(2)'s fill beyond the
  // compact stencil is mostly small, so the factors shrink at nearly the
  // iteration count of the full ILU(k) (LANN, τ 0.02: 22.2 -> 15.3 blocks a
  // row, 48 -> 49 iterations). With the kept 5×5 blocks in the two streams
  // of the full pattern's storage (analyse()) the solves' time follows the
  // kept bytes (LANN PCApply 3.2 -> 2.45 s; README, block dropping); stored
  // row by row, as before, it had saved memory, not time. Applies to the
  // next factor().
  void set_drop_tolerance(double tau) { drop_ = tau; }
  double drop_tolerance() const { return drop_; }

  std::size_t rows() const { return n_; }
  // stored blocks of L + U (diagonal included) that the solves read: after
  // a factor() with dropping the kept ones, otherwise the analysed pattern's
  std::size_t blocks() const { return scol_.empty() ? col_.size() : scol_.size(); }
  // (before the first factor(): the analysed pattern's)
  std::size_t pattern_blocks() const { return col_.size(); } // of the analysed ILU(k) pattern
  std::size_t bytes() const;                              // of the stored factors the solves read
  int levels() const { return levels_; }
  IluStorage storage() const { return storage_; }

private:
  int nv_ = 0, levels_ = 0;
  double relax_ = 0.0, drop_ = 0.0;
  IluStorage storage_ = IluStorage::Single;
  std::size_t n_ = 0;
  std::vector<int> perm_, iperm_;       // new → old, old → new
  std::vector<int> row_, col_, diag_;   // factor pattern in the new ordering; diag_[i] = position of (i, i)
  std::vector<int> at_;                 // per block of the analysed Jp: its position in the factors
  std::vector<char> fill_;              // per factor block: a fill block (level > 0)
  std::vector<int> srow_, scol_, sdiag_; // the stored (kept) blocks' pattern, made by factor()
  // where the kept 5×5 blocks are stored (factor(): L of all rows, then D U
  // of all rows from block total_l_), and whether the last factor() used
  // that layout
  std::vector<std::ptrdiff_t> loff_, duoff_;
  std::ptrdiff_t total_l_ = 0;
  bool split_ = false;
  bool real_ = false; // the last factor() had σ = 0 and its 5×5 bfloat16 blocks are stored real (25 values a block)
  void factor_any(const BlockCsr &A, const float *hi, const Bf16 *lo, const std::vector<int> *lump,
                  const std::vector<double> &volume, double sigma, double real_shift);
  // factor blocks, planar (re, im), in single, bfloat16 or double; sized for
  // the analysed pattern, not initialized (analyse())
  std::vector<float, DefaultInit<float>> f32_;
  std::vector<Bf16, DefaultInit<Bf16>> f16_;
  std::vector<double, DefaultInit<double>> f64_;
  mutable std::vector<double> work_;  // planar work vector of the solves with double factors
  mutable std::vector<float> work32_; // ... with single or bfloat16 factors (float arithmetic)
};

} // namespace sdeu
