// The frequency-domain operator's product y = (J + iσV) x (or, at a complex
// Laplace variable s = ρ + iσ, y = (J + sV) x) with J real in
// NV×NV blocks (jacobian_csr.hpp) and x, y complex, for m vectors stacked
// one after another: the kernel behind ShiftedOperator (shifted_operator.hpp),
// PETSc-free so that it is tested and measured on its own.
//
// Each real block multiplies the real and the imaginary part of its column
// block in one pass, so a product reads J's doubles once, for up to four
// stacked vectors at a time (the product is bound by the bytes of J streamed
// from memory). The 4×4 (2D) and 5×5 (3D) blocks have vector kernels; other
// sizes a plain loop.
#pragma once

#include <cstddef>
#include <vector>

#include "jacobian/jacobian_csr.hpp"
#include "simd/storage.hpp"

namespace sdeu {

// x, y: m vectors of J.rows()·J.nv complex values (interleaved re, im),
// `stride` doubles apart; volume: V per block row; rho: the real part of the
// shift (0 at a real frequency). y may not alias x.
void shifted_product(const BlockCsr &J, const double *volume, double sigma, const double *x, double *y, int m,
                     std::size_t stride, double rho = 0.0);

// J's values rounded to float, in the layout the float product reads: J.val's
// for blocks other than 5×5; a 5×5 block as rows 0–3 of each column, then
// row 4 (the split of the block ILU's 5×5 factors, precond/block_ilu.cpp,
// for real blocks). With `residue`, also what the rounding left, J − hi,
// as bfloat16 in the same layout: hi + lo is J to 2⁻³² relative per entry
// (float's rounding 2⁻²⁴ |J|, of which bfloat16 keeps all but 2⁻⁸), so J in
// double can be let go: 6 bytes an entry instead of 8 + 4 (ShiftedOperator,
// -lfd_operator_precision single with sdeu's block ILU).
struct FloatBlocks {
  std::vector<float, DefaultInit<float>> val; // hi: J rounded to float
  std::vector<Bf16, DefaultInit<Bf16>> lo;    // J − hi as bfloat16, or empty
  std::size_t x_cells = 0;         // cells of x a product reads: J's rows, and ghost columns past them
  mutable std::vector<float> work; // x rounded to float (5×5 blocks), kept from product to product
  bool empty() const { return val.empty(); }
};
FloatBlocks float_blocks(const BlockCsr &J, bool residue = false);

// Where float_blocks puts entry (m, n) (row m, column n) of an nv×nv block.
inline int float_slot(int nv, int m, int n) { return nv == 5 ? (m < 4 ? 4 * n + m : 20 + n) : n * nv + m; }

// J's values back in double from hi + lo (f made with `residue`), on J's
// pattern (its row, col): J.val is overwritten.
void restore_double(const FloatBlocks &f, BlockCsr &J);

// The same product with J's values rounded to float (`f`: float_blocks(J))
// for the Krylov iterations (ShiftedOperator's single-precision operator,
// -lfd_operator_precision single): half the bytes streamed per product. The
// 4×4 blocks sum in double, to the exact product of the rounded matrix; the
// 5×5 blocks in float as well, eight-wide (x rounded to float; the diagonal
// shift (ρ + iσ)V x in double): within (terms of the row + 2) · 2⁻²⁴ ·
// Σ|J||x| of the exact product, the standard bound of a float dot product,
// the order of J's own rounding. The true residual and the fallback operator
// use J in double, or hi + lo (split_product). J's values are not read (its
// pattern is).
void shifted_product(const BlockCsr &J, const FloatBlocks &f, const double *volume, double sigma, const double *x,
                     double *y, int m, std::size_t stride, double rho = 0.0);

// The product with J = hi + lo (f made with `residue`) in double arithmetic,
// J's values not read: the true residual when J in double was let go. A
// chunk of rows at a time is widened to double blocks (in cache) and goes
// through the double product's kernel.
void split_product(const BlockCsr &J, const FloatBlocks &f, const double *volume, double sigma, const double *x,
                   double *y, int m, std::size_t stride, double rho = 0.0);

} // namespace sdeu
