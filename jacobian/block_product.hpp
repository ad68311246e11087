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

namespace sdeu {

// x, y: m vectors of J.rows()·J.nv complex values (interleaved re, im),
// `stride` doubles apart; volume: V per block row; rho: the real part of the
// shift (0 at a real frequency). y may not alias x.
void shifted_product(const BlockCsr &J, const double *volume, double sigma, const double *x, double *y, int m,
                     std::size_t stride, double rho = 0.0);

// J's values rounded to float, in the layout the float product reads: J.val's
// for blocks other than 5×5; a 5×5 block as rows 0–3 of each column, then
// row 4 (the split of the block ILU's 5×5 factors, precond/block_ilu.cpp,
// for real blocks).
struct FloatBlocks {
  std::vector<float> val;
  std::size_t x_cells = 0;         // cells of x a product reads: J's rows, and ghost columns past them
  mutable std::vector<float> work; // x rounded to float (5×5 blocks), kept from product to product
  bool empty() const { return val.empty(); }
};
FloatBlocks float_blocks(const BlockCsr &J);

// The same product with J's values rounded to float (`f`: float_blocks(J))
// for the Krylov iterations (ShiftedOperator's single-precision operator,
// -lfd_operator_precision single): half the bytes streamed per product. The
// 4×4 blocks sum in double, to the exact product of the rounded matrix; the
// 5×5 blocks in float as well, eight-wide (x rounded to float; the diagonal
// shift (ρ + iσ)V x in double): within (terms of the row + 2) · 2⁻²⁴ ·
// Σ|J||x| of the exact product, the standard bound of a float dot product,
// the order of J's own rounding. The true residual and the fallback operator
// use J in double.
void shifted_product(const BlockCsr &J, const FloatBlocks &f, const double *volume, double sigma, const double *x,
                     double *y, int m, std::size_t stride, double rho = 0.0);

} // namespace sdeu
