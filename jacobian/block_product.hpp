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

#include "jacobian/jacobian_csr.hpp"

namespace sdeu {

// x, y: m vectors of J.rows()·J.nv complex values (interleaved re, im),
// `stride` doubles apart; volume: V per block row; rho: the real part of the
// shift (0 at a real frequency). y may not alias x.
void shifted_product(const BlockCsr &J, const double *volume, double sigma, const double *x, double *y, int m,
                     std::size_t stride, double rho = 0.0);

// The same with J's values rounded to float (`values`: J.val as float, the
// same layout) and the sums in double: half the bytes streamed per product,
// an operator within float rounding (6e-8 relative per entry) of J
// (ShiftedOperator's single-precision operator, -lfd_operator_precision).
void shifted_product(const BlockCsr &J, const float *values, const double *volume, double sigma, const double *x,
                     double *y, int m, std::size_t stride, double rho = 0.0);

} // namespace sdeu
