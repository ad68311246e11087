#include "jacobian/block_product.hpp"

#include "simd/simd.hpp"

#include <algorithm>
#include <cstring>

namespace sdeu {

namespace {

using simd::v4d;

// The blocks of row b + kAhead are prefetched while row b is multiplied
// (bench_core_blocks 160 32 40, 3D 7-point stencil, float J, 1 vector:
// 7.2 -> 6.0 ns per block; 16 rows ahead the same; prefetching the gathered
// x blocks as well was slower)
constexpr std::size_t kAhead = 8;

// y_b = Σ_c J_bc x_c + (ρ + iσ) V_b x_b for every block row b and each of
// the m stacked vectors (`stride` doubles apart); x, y interleaved (re, im)
template <class T>
void mult_blocks(int nv, std::size_t nb, const int *row, const int *col, const T *val, const double *vol,
                 double sigma, double rho, const double *x, double *y, int m, std::size_t stride) {
  double yr[8], yi[8];
  for (std::size_t b = 0; b < nb; ++b)
    for (int r = 0; r < m; ++r) {
      const double *xr_ = x + r * stride;
      for (int q = 0; q < nv; ++q) yr[q] = yi[q] = 0.0;
      for (int k = row[b]; k < row[b + 1]; ++k) {
        const T *a = val + std::size_t(k) * nv * nv;
        const double *xc = xr_ + 2 * std::size_t(col[k]) * nv;
        for (int q = 0; q < nv; ++q)
          for (int n = 0; n < nv; ++n) {
            yr[q] += double(a[n * nv + q]) * xc[2 * n];
            yi[q] += double(a[n * nv + q]) * xc[2 * n + 1];
          }
      }
      const double w = sigma * vol[b], wr = rho * vol[b];
      const double *xb = xr_ + 2 * b * nv;
      double *yb = y + r * stride + 2 * b * nv;
      for (int q = 0; q < nv; ++q) {
        yb[2 * q] = yr[q] + wr * xb[2 * q] - w * xb[2 * q + 1];
        yb[2 * q + 1] = yi[q] + wr * xb[2 * q + 1] + w * xb[2 * q];
      }
    }
}

// four values of a block column as doubles (float storage: widened)
SDEU_INLINE v4d load4(const double *p) { return simd::load4(p); }
SDEU_INLINE v4d load4(const float *p) {
  simd::v4f f;
  std::memcpy(&f, p, sizeof f);
  return __builtin_convertvector(f, v4d);
}

// Four-wide vectors over the rows of a block: the blocks are column-major,
// so rows 0–3 of column n times the scalar x_n (re, im broadcast) are one
// vector product each; a 5×5 block's row 4 (every fifth value) is scalar.
// Per block row the real and imaginary sums are interleaved into y once. NR
// stacked vectors at a time: each block is loaded once for all of them.
template <int NV, int NR, class T>
SDEU_INLINE void mult_rows(std::size_t nb, const int *row, const int *col, const T *val, const double *vol,
                           double sigma, double rho, const double *x, double *y, std::size_t stride) {
  static_assert(NV == 4 || NV == 5, "vector kernels for 4×4 and 5×5 blocks");
  for (std::size_t b = 0; b < nb; ++b) {
    if (b + kAhead < nb)
      simd::prefetch_lines(val + std::size_t(row[b + kAhead]) * NV * NV, val + std::size_t(row[b + kAhead + 1]) * NV * NV);
    v4d yr[NR], yi[NR];
    double yr4[NR], yi4[NR];
#pragma GCC unroll 4
    for (int r = 0; r < NR; ++r) yr[r] = v4d{0.0, 0.0, 0.0, 0.0}, yi[r] = yr[r], yr4[r] = yi4[r] = 0.0;
    for (int k = row[b]; k < row[b + 1]; ++k) {
      const T *a = val + std::size_t(k) * NV * NV;
      v4d an[NV];
#pragma GCC unroll 5
      for (int n = 0; n < NV; ++n) an[n] = load4(a + NV * n);
#pragma GCC unroll 4
      for (int r = 0; r < NR; ++r) {
        const double *xc = x + r * stride + 2 * NV * std::size_t(col[k]);
#pragma GCC unroll 5
        for (int n = 0; n < NV; ++n) {
          yr[r] += an[n] * xc[2 * n];
          yi[r] += an[n] * xc[2 * n + 1];
          if constexpr (NV == 5) {
            const double a4 = double(a[5 * n + 4]);
            yr4[r] += a4 * xc[2 * n], yi4[r] += a4 * xc[2 * n + 1];
          }
        }
      }
    }
    const double w = sigma * vol[b], wr = rho * vol[b];
#pragma GCC unroll 4
    for (int r = 0; r < NR; ++r) {
      const double *xb = x + r * stride + 2 * NV * b;
      double *yb = y + r * stride + 2 * NV * b;
      for (int m = 0; m < 4; ++m) {
        yb[2 * m] = yr[r][m] + wr * xb[2 * m] - w * xb[2 * m + 1];
        yb[2 * m + 1] = yi[r][m] + wr * xb[2 * m + 1] + w * xb[2 * m];
      }
      if constexpr (NV == 5) yb[8] = yr4[r] + wr * xb[8] - w * xb[9], yb[9] = yi4[r] + wr * xb[9] + w * xb[8];
    }
  }
}

// Compiled for x86-64-v3 (AVX2, FMA) and the baseline; the loader picks.
template <int NV, class T>
SDEU_MULTIVERSION void mult_blocks_simd(std::size_t nb, const int *row, const int *col, const T *val,
                                        const double *vol, double sigma, double rho, const double *x, double *y, int nrhs,
                                        std::size_t stride) {
  for (int r = 0; r < nrhs;) { // up to four stacked vectors per pass over J
    const double *xs = x + r * stride;
    double *ys = y + r * stride;
    switch (std::min(nrhs - r, 4)) {
    case 4: mult_rows<NV, 4, T>(nb, row, col, val, vol, sigma, rho, xs, ys, stride), r += 4; break;
    case 3: mult_rows<NV, 3, T>(nb, row, col, val, vol, sigma, rho, xs, ys, stride), r += 3; break;
    case 2: mult_rows<NV, 2, T>(nb, row, col, val, vol, sigma, rho, xs, ys, stride), r += 2; break;
    default: mult_rows<NV, 1, T>(nb, row, col, val, vol, sigma, rho, xs, ys, stride), r += 1;
    }
  }
}

} // namespace

namespace {
template <class T>
void product_any(const BlockCsr &J, const T *val, const double *volume, double sigma, const double *x, double *y,
                 int m, std::size_t stride, double rho) {
  const std::size_t nb = J.rows();
  const int *row = J.row.data(), *col = J.col.data();
  switch (J.nv) {
  case 4: mult_blocks_simd<4, T>(nb, row, col, val, volume, sigma, rho, x, y, m, stride); break;
  case 5: mult_blocks_simd<5, T>(nb, row, col, val, volume, sigma, rho, x, y, m, stride); break;
  default: mult_blocks<T>(J.nv, nb, row, col, val, volume, sigma, rho, x, y, m, stride);
  }
}
} // namespace

void shifted_product(const BlockCsr &J, const double *volume, double sigma, const double *x, double *y, int m,
                     std::size_t stride, double rho) {
  product_any<double>(J, J.val.data(), volume, sigma, x, y, m, stride, rho);
}

void shifted_product(const BlockCsr &J, const float *values, const double *volume, double sigma, const double *x,
                     double *y, int m, std::size_t stride, double rho) {
  product_any<float>(J, values, volume, sigma, x, y, m, stride, rho);
}

} // namespace sdeu
