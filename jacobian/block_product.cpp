#include "jacobian/block_product.hpp"

#include "simd/simd.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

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
        const double *xc = xr_ + 2 * std::ptrdiff_t(col[k]) * nv;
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
        const double *xc = x + r * stride + 2 * NV * std::ptrdiff_t(col[k]);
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

// 5×5 float blocks (float_blocks layout: a(0..3, n) at 4n, a(4, 0..4) at
// 20), float arithmetic: per cell and vector the work copy of x is
// X = [Re x(0..3), Im x(0..3)], then [Re x4, Im x4, 0 × 6] (16 floats). A
// block times x, rows 0–3, as one eight-wide vector [Re; Im]:
//   Σ_n [a(0..3, n); a(0..3, n)] · [Re x_n × 4; Im x_n × 4],
// the column loaded into both halves, the x pattern a permutation of X;
// row 4 lane-wise, [a(4, 0..3); a(4, 0..3)] · X summed over halves once per
// row, plus a(4, 4) x4. Seven multiply-adds a block instead of twenty, and no
// widening of J's values to double.
using simd::v8f;
using simd::v8i;
// floats per cell and vector in the work copy of x
constexpr std::size_t kCell = 16;
SDEU_INLINE v8f both_halves(const float *p) { // p[0..3] into both halves
  simd::v4f h;
  std::memcpy(&h, p, sizeof h);
  return __builtin_shufflevector(h, h, 0, 1, 2, 3, 0, 1, 2, 3);
}

template <int NR>
SDEU_INLINE void mult_rows5_float(std::size_t nb, std::size_t ncx, const int *row, const int *col, const float *val, const double *vol,
                                  double sigma, double rho, const float *xw, const double *x, double *y,
                                  std::size_t stride) {
  const std::size_t wstride = kCell * ncx; // floats per vector in xw
  for (std::size_t b = 0; b < nb; ++b) {
    if (b + kAhead < nb)
      simd::prefetch_lines(val + std::size_t(row[b + kAhead]) * 25, val + std::size_t(row[b + kAhead + 1]) * 25);
    v8f t0[NR], t1[NR], P[NR], S4[NR];
#pragma GCC unroll 4
    for (int r = 0; r < NR; ++r) t0[r] = v8f{}, t1[r] = v8f{}, P[r] = v8f{}, S4[r] = v8f{};
    for (int k = row[b]; k < row[b + 1]; ++k) {
      const float *a = val + std::size_t(k) * 25;
      const v8f c0 = both_halves(a), c1 = both_halves(a + 4), c2 = both_halves(a + 8), c3 = both_halves(a + 12),
                c4 = both_halves(a + 16), r4 = both_halves(a + 20);
      const float a44 = a[24];
#pragma GCC unroll 4
      for (int r = 0; r < NR; ++r) {
        const float *xc = xw + r * wstride + kCell * std::size_t(col[k]);
        const v8f X = simd::load8(xc), X4 = simd::load8(xc + 8); // [Re 0..3, Im 0..3], [Re 4, Im 4, 0...]
        t0[r] += c0 * __builtin_shuffle(X, v8i{0, 0, 0, 0, 4, 4, 4, 4});
        t1[r] += c1 * __builtin_shuffle(X, v8i{1, 1, 1, 1, 5, 5, 5, 5});
        t0[r] += c2 * __builtin_shuffle(X, v8i{2, 2, 2, 2, 6, 6, 6, 6});
        t1[r] += c3 * __builtin_shuffle(X, v8i{3, 3, 3, 3, 7, 7, 7, 7});
        t0[r] += c4 * __builtin_shuffle(X4, v8i{0, 0, 0, 0, 1, 1, 1, 1});
        P[r] += r4 * X;
        S4[r] += a44 * X4;
      }
    }
    const double w = sigma * vol[b], wr = rho * vol[b];
#pragma GCC unroll 4
    for (int r = 0; r < NR; ++r) {
      const v8f v = t0[r] + t1[r];
      const double *xb = x + r * stride + 10 * b;
      double *yb = y + r * stride + 10 * b;
      for (int m = 0; m < 4; ++m) {
        yb[2 * m] = double(v[m]) + wr * xb[2 * m] - w * xb[2 * m + 1];
        yb[2 * m + 1] = double(v[4 + m]) + wr * xb[2 * m + 1] + w * xb[2 * m];
      }
      const float re4 = (P[r][0] + P[r][1]) + (P[r][2] + P[r][3]) + S4[r][0];
      const float im4 = (P[r][4] + P[r][5]) + (P[r][6] + P[r][7]) + S4[r][1];
      yb[8] = double(re4) + wr * xb[8] - w * xb[9], yb[9] = double(im4) + wr * xb[9] + w * xb[8];
    }
  }
}

SDEU_MULTIVERSION void mult_blocks5_float(std::size_t nb, std::size_t ncx, const int *row, const int *col, const float *val,
                                          const double *vol, double sigma, double rho, const double *x, double *y,
                                          int nrhs, std::size_t stride, float *xw) {
  for (int r = 0; r < nrhs; ++r) { // x rounded to float, per cell [Re 0..3, Im 0..3, Re 4, Im 4, 0 × 6]
    const double *xr = x + r * stride;
    float *w = xw + std::size_t(r) * kCell * ncx;
    for (std::size_t c = 0; c < ncx; ++c, xr += 10, w += kCell) {
      for (int m = 0; m < 4; ++m) w[m] = float(xr[2 * m]), w[4 + m] = float(xr[2 * m + 1]);
      w[8] = float(xr[8]), w[9] = float(xr[9]);
      for (int m = 10; m < 16; ++m) w[m] = 0.0f;
    }
  }
  for (int r = 0; r < nrhs;) {
    const float *xs = xw + std::size_t(r) * kCell * ncx;
    const double *xd = x + r * stride;
    double *ys = y + r * stride;
    switch (std::min(nrhs - r, 4)) {
    case 4: mult_rows5_float<4>(nb, ncx, row, col, val, vol, sigma, rho, xs, xd, ys, stride), r += 4; break;
    case 3: mult_rows5_float<3>(nb, ncx, row, col, val, vol, sigma, rho, xs, xd, ys, stride), r += 3; break;
    case 2: mult_rows5_float<2>(nb, ncx, row, col, val, vol, sigma, rho, xs, xd, ys, stride), r += 2; break;
    default: mult_rows5_float<1>(nb, ncx, row, col, val, vol, sigma, rho, xs, xd, ys, stride), r += 1;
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

namespace {
// J's blocks rounded to float (and their residue) in float_blocks' layout;
// NV > 0 a block size known at compile time (the slots folded), else nv
template <int NV>
void round_to_float(int nvr, const double *a, std::size_t blocks, float *hi, Bf16 *lo) {
  const int nv = NV ? NV : nvr, nb2 = nv * nv;
  for (std::size_t k = 0; k < blocks; ++k, a += nb2, hi += nb2) {
    for (int n = 0; n < nv; ++n)
      for (int m = 0; m < nv; ++m) {
        const int e = float_slot(nv, m, n);
        const float h = float(a[nv * n + m]);
        hi[e] = h;
        if (lo) lo[e] = Bf16(a[nv * n + m] - double(h));
      }
    if (lo) lo += nb2;
  }
}
// hi + lo back to J's column-major double blocks
template <int NV>
void widen_to_double(int nvr, const float *hi, const Bf16 *lo, std::size_t blocks, double *a) {
  const int nv = NV ? NV : nvr, nb2 = nv * nv;
  for (std::size_t k = 0; k < blocks; ++k, a += nb2, hi += nb2, lo += nb2)
    for (int n = 0; n < nv; ++n)
      for (int m = 0; m < nv; ++m) {
        const int e = float_slot(nv, m, n);
        a[nv * n + m] = double(hi[e]) + double(lo[e]);
      }
}
void widen_any(int nv, const float *hi, const Bf16 *lo, std::size_t blocks, double *a) {
  switch (nv) {
  case 4: widen_to_double<4>(4, hi, lo, blocks, a); break;
  case 5: widen_to_double<5>(5, hi, lo, blocks, a); break;
  default: widen_to_double<0>(nv, hi, lo, blocks, a);
  }
}
} // namespace

FloatBlocks float_blocks(const BlockCsr &J, bool residue) {
  FloatBlocks f;
  f.x_cells = J.rows();
  for (int c : J.col) f.x_cells = std::max(f.x_cells, std::size_t(c) + 1);
  f.val.resize(J.val.size()); // every value written below: one pass over J
  if (residue) f.lo.resize(J.val.size());
  Bf16 *lo = residue ? f.lo.data() : nullptr;
  switch (J.nv) { // column-major a[nv n + m] -> float_slot(nv, m, n)
  case 4: round_to_float<4>(4, J.val.data(), J.col.size(), f.val.data(), lo); break;
  case 5: round_to_float<5>(5, J.val.data(), J.col.size(), f.val.data(), lo); break;
  default: round_to_float<0>(J.nv, J.val.data(), J.col.size(), f.val.data(), lo);
  }
  return f;
}

void restore_double(const FloatBlocks &f, BlockCsr &J) {
  const int nv = J.nv, nb2 = nv * nv;
  if (f.lo.size() != f.val.size() || f.val.size() != J.col.size() * std::size_t(nb2))
    throw std::runtime_error("restore_double: float values without their residue, or of another pattern");
  J.val.resize(f.val.size());
  widen_any(nv, f.val.data(), f.lo.data(), J.col.size(), J.val.data());
}

void split_product(const BlockCsr &J, const FloatBlocks &f, const double *volume, double sigma, const double *x,
                   double *y, int m, std::size_t stride, double rho) {
  const int nv = J.nv, nb2 = nv * nv;
  if (f.lo.size() != f.val.size() || f.val.size() != J.col.size() * std::size_t(nb2))
    throw std::runtime_error("split_product: float values without their residue, or of another pattern");
  // rows in chunks of about 64 KB of double blocks: widened, then the double kernel
  constexpr std::size_t kChunkBlocks = 320;
  std::vector<double> a;
  std::vector<int> row, col;
  const std::size_t nb = J.rows();
  for (std::size_t b0 = 0; b0 < nb;) {
    const int k0 = J.row[b0];
    std::size_t b1 = b0 + 1;
    while (b1 < nb && std::size_t(J.row[b1 + 1] - k0) <= kChunkBlocks) ++b1;
    const std::size_t blocks = std::size_t(J.row[b1] - k0);
    a.resize(blocks * nb2);
    widen_any(nv, f.val.data() + std::size_t(k0) * nb2, f.lo.data() + std::size_t(k0) * nb2, blocks, a.data());
    // the chunk as a matrix of its own whose row 0 is row b0: its columns
    // (and x, y, V) shifted by b0, so the kernel's diagonal x_b is x_(b0 + b)
    row.resize(b1 - b0 + 1), col.resize(blocks);
    for (std::size_t r = b0; r <= b1; ++r) row[r - b0] = J.row[r] - k0;
    for (std::size_t j = 0; j < blocks; ++j) col[j] = J.col[k0 + j] - int(b0);
    const double *xs = x + 2 * b0 * nv;
    double *ys = y + 2 * b0 * nv;
    switch (nv) {
    case 4: mult_blocks_simd<4, double>(b1 - b0, row.data(), col.data(), a.data(), volume + b0, sigma, rho, xs, ys, m, stride); break;
    case 5: mult_blocks_simd<5, double>(b1 - b0, row.data(), col.data(), a.data(), volume + b0, sigma, rho, xs, ys, m, stride); break;
    default: mult_blocks<double>(nv, b1 - b0, row.data(), col.data(), a.data(), volume + b0, sigma, rho, xs, ys, m, stride);
    }
    b0 = b1;
  }
}

void shifted_product(const BlockCsr &J, const FloatBlocks &f, const double *volume, double sigma, const double *x,
                     double *y, int m, std::size_t stride, double rho) {
  if (J.nv != 5) {
    product_any<float>(J, f.val.data(), volume, sigma, x, y, m, stride, rho);
    return;
  }
  if (f.work.size() < kCell * f.x_cells * std::size_t(m)) f.work.resize(kCell * f.x_cells * std::size_t(m));
  mult_blocks5_float(J.rows(), f.x_cells, J.row.data(), J.col.data(), f.val.data(), volume, sigma, rho, x, y, m, stride,
                     f.work.data());
}

} // namespace sdeu
