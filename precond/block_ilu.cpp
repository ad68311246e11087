#include "precond/block_ilu.hpp"

#include "jacobian/block_product.hpp"

#include "simd/simd.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <type_traits>
#include <stdexcept>
#include <string>

namespace sdeu {

namespace {

using cd = std::complex<double>;

using simd::load4;
using simd::load8;
using simd::store4;
using simd::store8;
using simd::v4d;
using simd::v8f;
using simd::v8i;

// A factor block is stored planar by columns: for each column n, its nv
// real parts, then its nv imaginary parts (a(m, n) at [2·nv·n + m] and
// [2·nv·n + nv + m]), as S (double, float or bfloat16).
// 5×5 blocks (3D) keep rows 0–3 and row 4 apart (slot() below).
// The triangular solves keep their work vector planar as well (per cell and
// right-hand side: nv real parts, then nv imaginary parts), so a block column
// times a scalar is one short SIMD vector operation with no shuffles: the
// solves are the hottest loop of a frequency sweep. The factorization works
// on planar rows in the same layout (double; float for 5×5 blocks stored in
// float or bfloat16) and rounds each finished row into storage (bfloat16
// 5×5 blocks: paired, see paired_index).
// This file is compiled with -fcx-limited-range: complex products are the
// plain formula, without the C99 Annex G inf/nan recovery (a library call per
// product), which the finite factors never need.

// --- the planar solve kernels ----------------------------------------------
// y_r −= A x_r (or y_r = A y_r for the inverted diagonal) for every
// right-hand side r; x, y planar (2·nv values per right-hand side, `stride`
// apart), in the solve's arithmetic W: double for double factors, float for
// single and bfloat16 ones. A preconditioner only has to be close to P⁻¹,
// so its application may round to float (relative 6e-8, far below what ILU
// drops) while the Krylov iteration, the operator and every vector stay in
// double and the solution meets the requested residual (checked as the true
// residual). Float arithmetic does twice the work per vector instruction.
//
// The 4×4 complex block (2D) in float is one eight-wide vector per column,
// c_n = [Re a(·,n); Im a(·,n)], and so is a cell's [Re y; Im y]:
//   A x = Σ_n c_n Re x_n + J Σ_n c_n Im x_n,   J [u; v] = [−v; u],
// which is eight multiply-adds and one swap of halves per block. In double
// it is four-wide vectors on the real and imaginary parts apart. AVX2 in the
// x86-64-v3 clone; the block is loaded once for all right-hand sides.
SDEU_INLINE v8f load8(const Bf16 *p) { // widen to float: a shift
  typedef unsigned short v8us __attribute__((vector_size(16)));
  typedef unsigned int v8ui __attribute__((vector_size(32)));
  v8us h;
  std::memcpy(&h, p, sizeof h);
  const v8ui w = __builtin_convertvector(h, v8ui) << 16;
  v8f f;
  std::memcpy(&f, &w, sizeof f);
  return f;
}
// J [u; v] = [−v; u] for the halves u, v of a column
SDEU_INLINE v8f rotate_j(v8f t) {
  const v8f sign = {-1.0f, -1.0f, -1.0f, -1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
  return __builtin_shuffle(t, v8i{4, 5, 6, 7, 0, 1, 2, 3}) * sign;
}

// A x for one cell of one right-hand side (float, 4×4)
SDEU_INLINE v8f times4(const v8f c[4], const float *x) {
  v8f tr = c[0] * x[0], ti = c[0] * x[4];
  for (int n = 1; n < 4; ++n) tr += c[n] * x[n], ti += c[n] * x[4 + n];
  return tr + rotate_j(ti);
}

template <class S> SDEU_INLINE void sub4(const S *a, const float *x, float *y, int nrhs, std::size_t stride) {
  v8f c[4];
  for (int n = 0; n < 4; ++n) c[n] = load8(a + 8 * n);
  for (int r = 0; r < nrhs; ++r, x += stride, y += stride) store8(y, load8(y) - times4(c, x));
}

template <class S> SDEU_INLINE void diag4(const S *a, float *y, int nrhs, std::size_t stride) {
  v8f c[4];
  for (int n = 0; n < 4; ++n) c[n] = load8(a + 8 * n);
  for (int r = 0; r < nrhs; ++r, y += stride) store8(y, times4(c, y));
}

SDEU_INLINE void sub4(const double *a, const double *x, double *y, int nrhs, std::size_t stride) {
  v4d ar[4], ai[4];
  for (int n = 0; n < 4; ++n) ar[n] = load4(a + 8 * n), ai[n] = load4(a + 8 * n + 4);
  for (int r = 0; r < nrhs; ++r, x += stride, y += stride) {
    v4d yr = load4(y), yi = load4(y + 4);
    for (int n = 0; n < 4; ++n) {
      const double xr = x[n], xi = x[4 + n];
      yr -= ar[n] * xr - ai[n] * xi;
      yi -= ar[n] * xi + ai[n] * xr;
    }
    store4(y, yr), store4(y + 4, yi);
  }
}

SDEU_INLINE void diag4(const double *a, double *y, int nrhs, std::size_t stride) {
  v4d ar[4], ai[4];
  for (int n = 0; n < 4; ++n) ar[n] = load4(a + 8 * n), ai[n] = load4(a + 8 * n + 4);
  for (int r = 0; r < nrhs; ++r, y += stride) {
    v4d tr = {0.0, 0.0, 0.0, 0.0}, ti = tr;
    for (int n = 0; n < 4; ++n) {
      const double xr = y[n], xi = y[4 + n];
      tr += ar[n] * xr - ai[n] * xi;
      ti += ar[n] * xi + ai[n] * xr;
    }
    store4(y, tr), store4(y + 4, ti);
  }
}

// any block size (3D: 5×5), in W arithmetic
template <class S, class W>
SDEU_INLINE void sub_n(int nv, const S *a, const W *x, W *y, int nrhs, std::size_t stride) {
  for (int r = 0; r < nrhs; ++r, x += stride, y += stride)
    for (int n = 0; n < nv; ++n) {
      const W xr = x[n], xi = x[nv + n];
      const S *c = a + 2 * nv * n;
      for (int m = 0; m < nv; ++m) {
        const W are = W(double(c[m])), aim = W(double(c[nv + m]));
        y[m] -= are * xr - aim * xi;
        y[nv + m] -= are * xi + aim * xr;
      }
    }
}

template <class S, class W> SDEU_INLINE void diag_n(int nv, const S *a, W *y, int nrhs, std::size_t stride) {
  W t[16];
  for (int r = 0; r < nrhs; ++r, y += stride) {
    for (int m = 0; m < 2 * nv; ++m) t[m] = 0.0;
    for (int n = 0; n < nv; ++n) {
      const W xr = y[n], xi = y[nv + n];
      const S *c = a + 2 * nv * n;
      for (int m = 0; m < nv; ++m) {
        const W are = W(double(c[m])), aim = W(double(c[nv + m]));
        t[m] += are * xr - aim * xi;
        t[nv + m] += are * xi + aim * xr;
      }
    }
    for (int m = 0; m < 2 * nv; ++m) y[m] = t[m];
  }
}

// --- the 5×5 (3D) blocks ------------------------------------------------------
// Ten values per column do not fill whole eight-wide vectors, so a 5×5
// block is stored with its rows 0–3 and its row 4 apart (50 values, no
// padding): for each column n the eight values [Re a(0..3, n); Im a(0..3, n)]
// (the 4×4 kernel's column vector), then row 4 as [Re a(4, 0..4); Im a(4, 0..4)].
// Rows 0–3 are the 4×4 kernel's column products; row 4 is a complex dot
// product over the five columns, lane-wise accumulated over the whole block
// row and summed across lanes once per cell. The factorization's work row
// uses the same layout (slot), so a finished row is rounded into storage as it is.
// Position of part p (0 real, 1 imaginary) of a(m, n) in a planar block:
template <int NV> SDEU_INLINE int slot(int nv, int n, int p, int m) {
  if constexpr (NV == 5) return m < 4 ? 8 * n + 4 * p + m : 40 + 5 * p + n;
  else return 2 * nv * n + nv * p + m;
}
// Storage is padded by this many values past the last block (and the float
// work vector past its last cell): the row-4 loads read eight values where
// five count, the three others masked to zero.
constexpr std::size_t kOverread = 8;
// floats per cell and right-hand side in the 5×5 float solves' work vector
constexpr std::size_t kPad5 = 16;

SDEU_INLINE v8f first5(v8f v) { // lanes 5–7 cleared (bitwise: safe for any bits there)
  return (v8f)((v8i)v & v8i{-1, -1, -1, -1, -1, 0, 0, 0});
}
SDEU_INLINE float lane_sum(v8f v) {
  simd::v4f lo, hi;
  std::memcpy(&lo, &v, sizeof lo);
  std::memcpy(&hi, reinterpret_cast<const char *>(&v) + sizeof lo, sizeof hi);
  const simd::v4f s = lo + hi;
  return (s[0] + s[2]) + (s[1] + s[3]);
}

// Float factors: y ← y − Σ_p A_p x_{col p} (Assign false) over the blocks
// [p0, p1) of a block row, or y ← A y (Assign true, p1 = p0 + 1: the
// inverted diagonal), float arithmetic, x and y planar per cell and padded to whole vectors,
// [Re 0..4, 0, 0, 0; Im 0..4, 0, 0, 0] (kPad5 floats): a cell is written by
// two eight-wide stores and read by loads that each lie in one of them, so
// the next row reads it straight from the store buffer (a vector load over
// several scalar stores cannot be forwarded and waits for them to reach the
// cache, on the critical path from row to row). Per block and right-hand
// side: ten multiply-adds on rows 0–3, four on row 4.
// The blocks in ascending order. Down (row5_paired and the double row5
// below): in descending order. Each row couples to its neighbour cell i ∓ 1,
// just solved, so the block of that neighbour goes last, where only its own
// products wait for it (ascending columns in L, descending in U). Measured
// (bench_core_blocks, 3D 7-point ILU(2)): faster with bfloat16 factors,
// slower with float ones, which keep the ascending order.
// Without prefetch a quarter of the samples sat on each block's first load;
// with the row-ahead prefetch (solve_rows, kAhead) the bfloat16 solve took
// 9.5 instead of 14.4 ns a block (bench_core_blocks 160 32 40, rows stored
// whole), while more accumulator chains per row changed nothing then.
template <bool Assign, class S>
SDEU_INLINE void row5(const S *F, const int *col, int p0, int p1, const float *y, std::size_t cell, float *yi,
                      int nrhs, std::size_t stride) {
  for (int r = 0; r < nrhs; ++r) {
    v8f t = {}, u = {}, P = {}, Q = {};
    for (int p = p0; p < p1; ++p) {
      const S *a = F + 50 * std::size_t(p);
      const float *x = Assign ? yi + stride * r : y + cell * col[p] + stride * r;
#pragma GCC unroll 5
      for (int n = 0; n < 5; ++n) {
        const v8f c = load8(a + 8 * n);
        t += c * x[n], u += c * x[8 + n];
      }
      const v8f X = load8(x), Xi = load8(x + 8), a4 = load8(a + 40), b4 = first5(load8(a + 45));
      P += a4 * X - b4 * Xi, Q += a4 * Xi + b4 * X; // lanes 5–7 of X, Xi: the zero padding
    }
    const v8f v = t + rotate_j(u); // [Re (A x)(0..3); Im (A x)(0..3)]
    const v8f re = __builtin_shuffle(v, v8f{lane_sum(P)}, v8i{0, 1, 2, 3, 8, 9, 9, 9}); // [Re 0..4, 0, 0, 0]
    const v8f im = __builtin_shuffle(v, v8f{lane_sum(Q)}, v8i{4, 5, 6, 7, 8, 9, 9, 9});
    float *z = yi + stride * r;
    if constexpr (Assign) store8(z, re), store8(z + 8, im);
    else store8(z, load8(z) - re), store8(z + 8, load8(z + 8) - im);
  }
}

// bfloat16 5×5 blocks are stored paired, so that one 32-byte load and one
// integer operation give a whole column as floats: a bfloat16 is the upper
// half of a float, and a 32-bit word holding two of them is both a float (the
// upper one, its lower half masked) and, shifted left by 16, the other. With
// the plain layout each column took a 16-byte load and five operations to
// widen (GCC 12 splits the 8 × 16 -> 8 × 32-bit conversion into two halves),
// more than the multiply-adds it fed. The 50 values of a block, as 25 words
// (lower, upper):
//   words  0– 7  (c0[j], c1[j])   c_n = [Re a(0..3, n); Im a(0..3, n)]
//   words  8–15  (c2[j], c3[j])
//   words 16–23  (c4[j], r[j])    r = [Re a(4, 0..3); Im a(4, 0..3)]
//   word  24     (Re a(4, 4), Im a(4, 4))
// paired_index maps a position of the planar work layout (slot<5>) to its
// place in the stored block; the factorization writes and reads the stored
// factors through it, the solves read them as above. The solves' work
// vector is laid out to match, per cell and right-hand side
// [Re y(0..3), Im y(0..3), Re y4, Im y4, 0 × 6] (kPad5 floats): rows 0–3 of
// a block times x are the 4×4 kernel's column products, row 4 is r times
// [Re x(0..3), Im x(0..3)] (and that vector with its halves swapped) summed
// across lanes once per cell, plus a(4, 4) x4 on the side.
constexpr int paired_index(int s) {
  if (s < 40) { // column n = s / 8, value j = s % 8
    const int n = s / 8, j = s % 8;
    return n < 4 ? 16 * (n / 2) + 2 * j + n % 2 : 32 + 2 * j;
  }
  const int p = (s - 40) / 5, n = (s - 40) % 5; // row 4: part p of a(4, n)
  return n < 4 ? 33 + 2 * (4 * p + n) : 48 + p;
}
struct PairedTable {
  int at[50];
  constexpr PairedTable() : at() {
    for (int e = 0; e < 50; ++e) at[e] = paired_index(e);
  }
};
constexpr PairedTable kPaired;
template <int NV, class S> constexpr bool paired_layout() { return NV == 5 && std::is_same_v<S, Bf16>; }
// the stored place of work-layout position s within a block
template <int NV, class S> SDEU_INLINE int stored(int s) {
  if constexpr (paired_layout<NV, S>()) return kPaired.at[s];
  else return s;
}

typedef unsigned int v8ui __attribute__((vector_size(32)));
// eight words of bfloat16 pairs: their lower halves as floats, their upper halves as floats
SDEU_INLINE void widen_pairs(const Bf16 *p, v8f &lo, v8f &hi) {
  v8ui w;
  std::memcpy(&w, p, sizeof w);
  const v8ui upper = w & 0xFFFF0000u, lower = w << 16;
  std::memcpy(&lo, &lower, sizeof lo);
  std::memcpy(&hi, &upper, sizeof hi);
}
SDEU_INLINE float upper_float(std::uint32_t w) {
  const std::uint32_t u = w & 0xFFFF0000u;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// row5 for paired bfloat16 blocks (layout above): y ← y − Σ_p A_p x_{col p},
// or y ← A y (Assign, the inverted diagonal). Three accumulator chains for
// rows 0–3 (columns 0 and 3, 1 and 4, 2), each two products deep per block.
template <bool Assign, bool Down = false>
SDEU_INLINE void row5_paired(const Bf16 *F, const int *col, int p0, int p1, const float *y, std::size_t cell,
                             float *yi, int nrhs, std::size_t stride) {
  for (int r = 0; r < nrhs; ++r) {
    v8f t0 = {}, u0 = {}, t1 = {}, u1 = {}, t2 = {}, u2 = {}, P = {}, Q = {};
    float p4 = 0.0f, q4 = 0.0f; // a(4, 4) x4
    for (int s = 0; s < p1 - p0; ++s) {
      const int p = Down ? p1 - 1 - s : p0 + s;
      const Bf16 *a = F + 50 * std::size_t(p);
      const float *x = Assign ? yi + stride * r : y + cell * col[p] + stride * r;
      v8f c0, c1, c2, c3, c4, rr;
      widen_pairs(a, c0, c1);
      widen_pairs(a + 16, c2, c3);
      widen_pairs(a + 32, c4, rr);
      std::uint32_t w44;
      std::memcpy(&w44, a + 48, sizeof w44);
      const float ar = upper_float(w44 << 16), ai = upper_float(w44);
      const float xr4 = x[8], xi4 = x[9];
      t0 += c0 * x[0], u0 += c0 * x[4];
      t1 += c1 * x[1], u1 += c1 * x[5];
      t2 += c2 * x[2], u2 += c2 * x[6];
      t0 += c3 * x[3], u0 += c3 * x[7];
      t1 += c4 * xr4, u1 += c4 * xi4;
      const v8f Z = load8(x); // [Re x(0..3), Im x(0..3)]
      P += rr * Z, Q += rr * __builtin_shuffle(Z, v8i{4, 5, 6, 7, 0, 1, 2, 3});
      p4 += ar * xr4 - ai * xi4, q4 += ar * xi4 + ai * xr4;
    }
    const v8f v = (t0 + t1 + t2) + rotate_j(u0 + u1 + u2); // [Re (A x)(0..3); Im (A x)(0..3)]
    // Re (A x)4: lanes 0–3 of P less lanes 4–7; Im: every lane of Q
    simd::v4f plo, phi;
    std::memcpy(&plo, &P, sizeof plo);
    std::memcpy(&phi, reinterpret_cast<const char *>(&P) + sizeof plo, sizeof phi);
    const simd::v4f d = plo - phi;
    const float re4 = (d[0] + d[2]) + (d[1] + d[3]) + p4, im4 = lane_sum(Q) + q4;
    float *z = yi + stride * r;
    if constexpr (Assign) store8(z, v), z[8] = re4, z[9] = im4;
    else store8(z, load8(z) - v), z[8] -= re4, z[9] -= im4;
  }
}

// Real 5×5 bfloat16 blocks (the factors of J + ρV, σ = 0: BlockIlu::
// real_factors), 25 values each, written by factor_rows_real5:
//   values  0–15  pairs (c01[j], c23[j]), j = 0..7: c01 = [a(0..3, 0); a(0..3, 1)],
//                 c23 = [a(0..3, 2); a(0..3, 3)] (widen_pairs gives both)
//   values 16–19  a(0..3, 4)
//   values 20–23  a(4, 0..3)
//   value  24     a(4, 4)
// applied to the real and the imaginary part of the paired work vector
// ([Re x(0..3), Im x(0..3), Re x4, Im x4, 0 × 6], row5_paired) at once:
// c01 times [Re x0 × 4; Re x1 × 4] puts column 0's and column 1's share of
// Re (A x)(0..3) in the two halves (summed once per cell), and the same with
// the imaginary parts; a(0..3, 4) twice times [Re x4 × 4; Im x4 × 4] is
// column 4's share of both; [a(4, 0..3); a(4, 0..3)] times [Re x(0..3);
// Im x(0..3)] is row 4's, summed across each half once per cell. Per block
// six eight-wide multiply-adds and two scalar ones (the complex blocks:
// twelve and four) on half the bytes: bench_core_blocks 160 32 40, ILU(2),
// 4.0 against 6.0 ns a block. Each solved cell kept expanded instead (every
// operand one load, no shuffle) was slower on the LANN wing (its work
// vector three times the size), as were two sets of accumulators (register
// spills; bench/results/lann_kernels.md, "Real factors").
SDEU_INLINE v8f load4_twice(const Bf16 *p) { // four bfloat16 widened to floats, in both halves
  typedef unsigned short v4us __attribute__((vector_size(8)));
  typedef unsigned int v4ui __attribute__((vector_size(16)));
  v4us h;
  std::memcpy(&h, p, sizeof h);
  const v4ui w = __builtin_convertvector(h, v4ui) << 16;
  simd::v4f f;
  std::memcpy(&f, &w, sizeof f);
  return __builtin_shufflevector(f, f, 0, 1, 2, 3, 0, 1, 2, 3);
}
SDEU_INLINE float bf16_float(Bf16 b) { return upper_float(std::uint32_t(b.bits) << 16); }
constexpr std::size_t kRealBlock5 = 25;

template <bool Assign, bool Down = false>
SDEU_INLINE void row5_real(const Bf16 *F, const int *col, int p0, int p1, const float *y, std::size_t cell,
                           float *yi, int nrhs, std::size_t stride) {
  for (int r = 0; r < nrhs; ++r) {
    v8f t0 = {}, t1 = {}, u0 = {}, u1 = {}, w = {}, P = {};
    float p4 = 0.0f, q4 = 0.0f; // a(4, 4) x4
    for (int s = 0; s < p1 - p0; ++s) {
      const int p = Down ? p1 - 1 - s : p0 + s;
      const Bf16 *a = F + kRealBlock5 * std::size_t(p);
      const float *x = Assign ? yi + stride * r : y + cell * col[p] + stride * r;
      v8f c01, c23;
      widen_pairs(a, c01, c23);
      const v8f c4 = load4_twice(a + 16), r4 = load4_twice(a + 20);
      const float a44 = bf16_float(a[24]), xr4 = x[8], xi4 = x[9];
      const v8f Z = load8(x); // [Re x(0..3), Im x(0..3)]
      // [x_n × 4; x_{n+1} × 4] from the pair (x_n, x_{n+1}) broadcast: an in-lane permutation
      const auto pair = [&](int o) {
        double d;
        std::memcpy(&d, x + o, sizeof d);
        const v4d b = {d, d, d, d};
        v8f f;
        std::memcpy(&f, &b, sizeof f);
        return __builtin_shuffle(f, v8i{0, 0, 0, 0, 5, 5, 5, 5});
      };
      t0 += c01 * pair(0);
      t1 += c23 * pair(2);
      u0 += c01 * pair(4);
      u1 += c23 * pair(6);
      w += c4 * v8f{xr4, xr4, xr4, xr4, xi4, xi4, xi4, xi4};
      P += r4 * Z;
      p4 += a44 * xr4, q4 += a44 * xi4;
    }
    const v8f t = t0 + t1, u = u0 + u1;
    // [Re (A x)(0..3); Im (A x)(0..3)]: the halves of t and of u summed, plus w
    const v8f v = __builtin_shuffle(t, u, v8i{0, 1, 2, 3, 8, 9, 10, 11}) +
                  __builtin_shuffle(t, u, v8i{4, 5, 6, 7, 12, 13, 14, 15}) + w;
    const float re4 = (P[0] + P[2]) + (P[1] + P[3]) + p4, im4 = (P[4] + P[6]) + (P[5] + P[7]) + q4;
    float *z = yi + stride * r;
    if constexpr (Assign) store8(z, v), z[8] = re4, z[9] = im4;
    else store8(z, load8(z) - v), z[8] -= re4, z[9] -= im4;
  }
}

// the same in double (double factors): rows 0–3 four-wide, row 4 scalar
template <bool Assign, bool Down = false>
SDEU_INLINE void row5(const double *F, const int *col, int p0, int p1, const double *y, std::size_t cell, double *yi,
                      int nrhs, std::size_t stride) {
  for (int r = 0; r < nrhs; ++r) {
    v4d tr = {0.0, 0.0, 0.0, 0.0}, ti = tr;
    double r4 = 0.0, i4 = 0.0;
    for (int s = 0; s < p1 - p0; ++s) {
      const int p = Down ? p1 - 1 - s : p0 + s;
      const double *a = F + 50 * std::size_t(p);
      const double *x = Assign ? yi + stride * r : y + cell * col[p] + stride * r;
#pragma GCC unroll 5
      for (int n = 0; n < 5; ++n) {
        const v4d ar = load4(a + 8 * n), ai = load4(a + 8 * n + 4);
        const double xr = x[n], xi = x[5 + n];
        tr += ar * xr - ai * xi, ti += ar * xi + ai * xr;
        r4 += a[40 + n] * xr - a[45 + n] * xi, i4 += a[40 + n] * xi + a[45 + n] * xr;
      }
    }
    double *z = yi + stride * r;
    if constexpr (Assign) {
      for (int m = 0; m < 4; ++m) z[m] = tr[m], z[5 + m] = ti[m];
      z[4] = r4, z[9] = i4;
    } else {
      for (int m = 0; m < 4; ++m) z[m] -= tr[m], z[5 + m] -= ti[m];
      z[4] -= r4, z[9] -= i4;
    }
  }
}

// in place inverse of a complex nv×nv block by Gauss–Jordan with partial
// pivoting; false when singular (no usable pivot)
template <int NV> bool invert_block(int nvr, std::complex<double> *A) {
  const int nv = NV ? NV : nvr;
  std::vector<std::complex<double>> M(A, A + nv * nv), I(nv * nv, 0.0);
  for (int i = 0; i < nv; ++i) I[i * nv + i] = 1.0;
  // pivots compared by |z|² (no square root; libstdc++'s std::norm takes one)
  auto norm = [](const std::complex<double> &z) { return z.real() * z.real() + z.imag() * z.imag(); };
  double scale2 = 0.0;
  for (int e = 0; e < nv * nv; ++e) scale2 = std::max(scale2, norm(M[e]));
  if (!(scale2 > 0.0) || !std::isfinite(scale2)) return false;
  for (int c = 0; c < nv; ++c) {
    int p = c;
    for (int r = c + 1; r < nv; ++r)
      if (norm(M[r * nv + c]) > norm(M[p * nv + c])) p = r;
    if (!(norm(M[p * nv + c]) > 1e-28 * scale2)) return false; // |pivot| ≤ 1e-14 max |a|
    if (p != c)
      for (int k = 0; k < nv; ++k) std::swap(M[p * nv + k], M[c * nv + k]), std::swap(I[p * nv + k], I[c * nv + k]);
    const std::complex<double> inv = 1.0 / M[c * nv + c];
    for (int k = 0; k < nv; ++k) M[c * nv + k] *= inv, I[c * nv + k] *= inv;
    for (int r = 0; r < nv; ++r) {
      if (r == c) continue;
      const std::complex<double> f = M[r * nv + c];
      if (f == 0.0) continue;
      for (int k = 0; k < nv; ++k) M[r * nv + k] -= f * M[c * nv + k], I[r * nv + k] -= f * I[c * nv + k];
    }
  }
  std::copy(I.begin(), I.end(), A);
  return true;
}

// --- the factorization ------------------------------------------------------
// C = A B (Sub false) or C −= A B (Sub true), for A and C planar double
// blocks of the work row and B the stored factor block at B (planar, S):
// column n of C is Σ_k (column k of A) b(k, n), four-wide vectors on the real
// and imaginary parts in 2D.
template <int NV, bool Sub, class S> SDEU_INLINE void planar_times(int nvr, const double *A, const S *B, double *C) {
  if constexpr (NV == 4) {
    v4d ar[4], ai[4];
    for (int k = 0; k < 4; ++k) ar[k] = load4(A + 8 * k), ai[k] = load4(A + 8 * k + 4);
    for (int n = 0; n < 4; ++n) {
      v4d cr = {0.0, 0.0, 0.0, 0.0}, ci = cr;
      for (int k = 0; k < 4; ++k) {
        const double br = double(B[8 * n + k]), bi = double(B[8 * n + 4 + k]);
        cr += ar[k] * br - ai[k] * bi;
        ci += ar[k] * bi + ai[k] * br;
      }
      if constexpr (Sub) store4(C + 8 * n, load4(C + 8 * n) - cr), store4(C + 8 * n + 4, load4(C + 8 * n + 4) - ci);
      else store4(C + 8 * n, cr), store4(C + 8 * n + 4, ci);
    }
  } else if constexpr (NV == 5) { // rows 0–3 four-wide, row 4 scalar (layout: slot<5>)
    v4d ar[5], ai[5];
    double r4[5], i4[5];
    for (int k = 0; k < 5; ++k)
      ar[k] = load4(A + 8 * k), ai[k] = load4(A + 8 * k + 4), r4[k] = A[40 + k], i4[k] = A[45 + k];
#pragma GCC unroll 5
    for (int n = 0; n < 5; ++n) {
      v4d cr = {0.0, 0.0, 0.0, 0.0}, ci = cr;
      double sr = 0.0, si = 0.0;
#pragma GCC unroll 5
      for (int k = 0; k < 5; ++k) {
        const double br = double(B[stored<5, S>(slot<5>(5, n, 0, k))]), bi = double(B[stored<5, S>(slot<5>(5, n, 1, k))]);
        cr += ar[k] * br - ai[k] * bi, ci += ar[k] * bi + ai[k] * br;
        sr += r4[k] * br - i4[k] * bi, si += r4[k] * bi + i4[k] * br;
      }
      if constexpr (Sub) {
        store4(C + 8 * n, load4(C + 8 * n) - cr), store4(C + 8 * n + 4, load4(C + 8 * n + 4) - ci);
        C[40 + n] -= sr, C[45 + n] -= si;
      } else {
        store4(C + 8 * n, cr), store4(C + 8 * n + 4, ci);
        C[40 + n] = sr, C[45 + n] = si;
      }
    }
  } else {
    const int nv = nvr;
    for (int n = 0; n < nv; ++n) {
      double cr[8] = {}, ci[8] = {};
      for (int k = 0; k < nv; ++k) {
        const double br = double(B[2 * nv * n + k]), bi = double(B[2 * nv * n + nv + k]);
        const double *a = A + 2 * nv * k;
        for (int m = 0; m < nv; ++m) cr[m] += a[m] * br - a[nv + m] * bi, ci[m] += a[m] * bi + a[nv + m] * br;
      }
      double *c = C + 2 * nv * n;
      for (int m = 0; m < nv; ++m) {
        if constexpr (Sub) c[m] -= cr[m], c[nv + m] -= ci[m];
        else c[m] = cr[m], c[nv + m] = ci[m];
      }
    }
  }
}

// The same for the 5×5 work row in float (reduced-precision factors: the
// factorization's arithmetic in float, as the solves': its rounding, 6e-8,
// is far below the bfloat16 or float storage's): column n of C as one
// eight-wide vector [Re; Im] of rows 0–3, Σ_k c_k Re b(k, n) + J Σ_k c_k
// Im b(k, n) (the 4×4 solve kernel's product, times4), row 4 scalar.
template <int NV, bool Sub, class S> SDEU_INLINE void planar_times(int nvr, const float *A, const S *B, float *C) {
  static_assert(NV == 5, "float work rows for 5×5 blocks");
  v8f ac[5];
  float r4[5], i4[5];
#pragma GCC unroll 5
  for (int k = 0; k < 5; ++k) ac[k] = load8(A + 8 * k), r4[k] = A[40 + k], i4[k] = A[45 + k];
#pragma GCC unroll 5
  for (int n = 0; n < 5; ++n) {
    v8f tr = {}, ti = {};
    float sr = 0.0f, si = 0.0f;
#pragma GCC unroll 5
    for (int k = 0; k < 5; ++k) {
      const float br = float(double(B[stored<5, S>(slot<5>(5, n, 0, k))])), bi = float(double(B[stored<5, S>(slot<5>(5, n, 1, k))]));
      tr += ac[k] * br, ti += ac[k] * bi;
      sr += r4[k] * br - i4[k] * bi, si += r4[k] * bi + i4[k] * br;
    }
    const v8f c = tr + rotate_j(ti);
    if constexpr (Sub) store8(C + 8 * n, load8(C + 8 * n) - c), C[40 + n] -= sr, C[45 + n] -= si;
    else store8(C + 8 * n, c), C[40 + n] = sr, C[45 + n] = si;
  }
}

// Row by row (IKJ), the work row W planar like the stored blocks (in double, or float for 5×5 reduced-precision factors):
// W_ik ← W_ik U_kk⁻¹ for the columns k < i of the row, W_ij −= W_ik U_kj
// for the columns j > k that the pattern of row i has (the others are the
// dropped fill: with `relax` = ω, ω times their sum goes to the diagonal
// block); then the diagonal block is inverted and the row rounded into
// storage.
// With `drop` = τ > 0, a fill block (fill[p]: level > 0) of L or U whose
// Frobenius norm is below τ times that of the row's diagonal block of P(ω)
// is dropped as it arises: left out of the updates of its own row (an L
// block) and of the rows below (a U block), and not stored. The rows are
// written compacted, the kept blocks one after another, with their pattern
// srow/scol/sdiag (without dropping: the analysed pattern): a row only reads
// the rows above it, already compacted, so the factors take the memory of
// the kept blocks alone, and memory not reached is never touched.
// Returns the (original) block row of a singular pivot, or −1; no exception
// leaves a multiversioned function (with GCC 12, one thrown through a target_clones function ended the program).
// `blocks` finished planar blocks of the work row rounded into storage (the
// paired bfloat16 layout: each value to its stored place)
template <int NV, class S, class R> SDEU_INLINE void round_blocks(int pb, const R *w, std::size_t blocks, S *out) {
  if constexpr (paired_layout<NV, S>())
    for (std::size_t b = 0; b < blocks; ++b, w += pb, out += pb)
      for (int e = 0; e < pb; ++e) out[kPaired.at[e]] = S(double(w[e]));
  else
    for (std::size_t e = 0; e < std::size_t(pb) * blocks; ++e) out[e] = S(double(w[e]));
}

// Σ w_e² over a work-row block of `values` entries (products in the work row's
// arithmetic, summed in double): the drop test's squared Frobenius norm
template <class R> SDEU_INLINE double squared_norm(const R *w, int values) {
  double s2 = 0.0;
  for (int e = 0; e < values; ++e) s2 += w[e] * w[e];
  return s2;
}

template <int NV, class S>
SDEU_MULTIVERSION int factor_rows(int nvr, std::size_t n, const std::vector<int> &row, const std::vector<int> &col,
                 const std::vector<int> &diag, const std::vector<int> &perm,
                 const BlockCsr &Jp, const float *hi, const Bf16 *lo, const int *lump, const int *at,
                 const std::vector<double> &volume, double sigma, double real_shift, double relax, double drop, const char *fill,
                 std::vector<int> &srow, std::vector<int> &scol, std::vector<int> &sdiag, std::ptrdiff_t *loff,
                 std::ptrdiff_t *duoff, std::ptrdiff_t total_l, S *F) {
  const int nv = NV ? NV : nvr, nb2 = nv * nv, pb = 2 * nb2; // values per planar block
  // two streams (loff, duoff given): the kept L blocks of every row one after
  // another from F, the kept D U blocks from block total_l (the analysed
  // pattern's L count) on; loff[i], duoff[i] set here as each row is stored
  std::ptrdiff_t nl_kept = 0, ndu_kept = 0;
  // the work row's arithmetic: float for 5×5 blocks stored in float or bfloat16, otherwise double
  using R = std::conditional_t<NV == 5 && !std::is_same_v<S, double>, float, double>;
  std::vector<int> pos(n, -1);
  std::vector<R> W, L(pb), dropped(pb);
  std::vector<char> keep;
  std::vector<cd> D(nb2);
  srow.assign(1, 0);
  scol.clear();
  scol.reserve(col.size());
  sdiag.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const int p0 = row[i], p1 = row[i + 1], len = p1 - p0;
    W.assign(std::size_t(pb) * len, 0.0);
    if (drop > 0.0) keep.assign(len, 1);
    for (int p = p0; p < p1; ++p) pos[col[p]] = p - p0;
    // the blocks of the row (column-major real), each added to its position:
    // its own entry, or the one a lumping map sends it to
    // (J as float, hi, and its residue, lo: float_blocks' layout)
    for (int k = Jp.row[perm[i]]; k < Jp.row[perm[i] + 1]; ++k) {
      R *w = W.data() + std::size_t(pb) * (at[lump ? lump[k] : k] - p0);
      if (hi) {
        const float *h = hi + std::size_t(k) * nb2;
        const Bf16 *l = lo ? lo + std::size_t(k) * nb2 : nullptr;
        for (int c = 0; c < nv; ++c)
          for (int m = 0; m < nv; ++m) {
            const int e = float_slot(nv, m, c);
            if constexpr (std::is_same_v<R, float>) w[slot<NV>(nv, c, 0, m)] += h[e]; // = float(J's double)
            else w[slot<NV>(nv, c, 0, m)] += double(h[e]) + (l ? double(l[e]) : 0.0);
          }
        continue;
      }
      const double *a = Jp.block(k);
      for (int c = 0; c < nv; ++c)
        for (int m = 0; m < nv; ++m) w[slot<NV>(nv, c, 0, m)] += R(a[c * nv + m]);
    }
    R *Wd = W.data() + std::size_t(pb) * (diag[i] - p0);
    if (relax != 0.0) std::fill(dropped.begin(), dropped.end(), 0.0);
    for (int m = 0; m < nv; ++m) {
      Wd[slot<NV>(nv, m, 0, m)] += real_shift * volume[perm[i]];
      Wd[slot<NV>(nv, m, 1, m)] += sigma * volume[perm[i]];
    }
    // the drop threshold, squared: (τ ‖P_ii‖_F)²
    double drop2 = 0.0;
    if (drop > 0.0) drop2 = squared_norm(Wd, pb) * drop * drop;
    const auto small = [&](int p) {
      return drop2 != 0.0 && fill[p] && squared_norm(W.data() + std::size_t(pb) * (p - p0), pb) < drop2;
    };
    for (int p = p0; p < diag[i]; ++p) { // L part, ascending columns k < i
      if (small(p)) {
        keep[p - p0] = 0;
        continue;
      }
      const int k = col[p];
      R *Wp = W.data() + std::size_t(pb) * (p - p0);
      const std::ptrdiff_t du = duoff ? duoff[k] : 0; // where row k's diagonal and U blocks are stored
      planar_times<NV, false>(nv, Wp, F + std::size_t(pb) * std::size_t(sdiag[k] + du), L.data()); // L_ik = W_ik U_kk⁻¹
      std::copy(L.begin(), L.end(), Wp);
      for (int q = sdiag[k] + 1; q < srow[k + 1]; ++q) { // the kept U blocks of row k
        const int j = pos[scol[q]];
        const S *U = F + std::size_t(pb) * std::size_t(q + du);
        if (j >= 0) planar_times<NV, true>(nv, L.data(), U, W.data() + std::size_t(pb) * j);
        else if (relax != 0.0) planar_times<NV, true>(nv, L.data(), U, dropped.data());
      }
    }
    if (relax != 0.0) // relaxed modified ILU: ω × the fill dropped from the row onto its diagonal block
      for (int e = 0; e < pb; ++e) Wd[e] += relax * dropped[e];
    if (drop2 > 0.0) // U part: the small fill dropped
      for (int p = diag[i] + 1; p < p1; ++p) keep[p - p0] = !small(p);
    for (int m = 0; m < nv; ++m) // row-major interleaved for the inversion
      for (int c = 0; c < nv; ++c) D[m * nv + c] = cd(Wd[slot<NV>(nv, c, 0, m)], Wd[slot<NV>(nv, c, 1, m)]);
    if (!invert_block<NV>(nv, D.data())) return perm[i];
    for (int m = 0; m < nv; ++m)
      for (int c = 0; c < nv; ++c)
        Wd[slot<NV>(nv, c, 0, m)] = D[m * nv + c].real(), Wd[slot<NV>(nv, c, 1, m)] = D[m * nv + c].imag();
    const int s0 = int(scol.size()); // where row i's kept blocks start in scol
    if (drop2 == 0.0) { // nothing dropped: the row as it is, one contiguous rounding (or two: L, and D U)
      sdiag[i] = s0 + (diag[i] - p0);
      if (loff) {
        const std::size_t nl = std::size_t(diag[i] - p0); // L blocks
        loff[i] = nl_kept - s0, duoff[i] = total_l + ndu_kept - sdiag[i];
        S *outl = F + std::size_t(pb) * std::size_t(nl_kept), *outu = F + std::size_t(pb) * std::size_t(total_l + ndu_kept);
        round_blocks<NV>(pb, W.data(), nl, outl);
        round_blocks<NV>(pb, W.data() + std::size_t(pb) * nl, std::size_t(len) - nl, outu);
        nl_kept += std::ptrdiff_t(nl), ndu_kept += std::ptrdiff_t(len) - std::ptrdiff_t(nl);
      } else
        round_blocks<NV>(pb, W.data(), std::size_t(len), F + std::size_t(pb) * scol.size());
      scol.insert(scol.end(), col.begin() + p0, col.begin() + p1);
      for (int p = p0; p < p1; ++p) pos[col[p]] = -1;
      srow.push_back(int(scol.size()));
      continue;
    }
    if (loff) { // the kept L blocks counted first: row i's offsets in the two streams
      int kl = 0;
      for (int p = p0; p < diag[i]; ++p) kl += keep[p - p0];
      sdiag[i] = s0 + kl; // the diagonal block is never fill, always kept
      loff[i] = nl_kept - s0, duoff[i] = total_l + ndu_kept - sdiag[i];
    }
    for (int p = p0; p < p1; ++p) { // the kept blocks rounded into storage, in the layout of W
      pos[col[p]] = -1;
      if (!keep[p - p0]) continue;
      if (p == diag[i]) sdiag[i] = int(scol.size());
      S *out = !loff ? F + std::size_t(pb) * scol.size()
               : p < diag[i] ? F + std::size_t(pb) * std::size_t(nl_kept++)
                             : F + std::size_t(pb) * std::size_t(total_l + ndu_kept++);
      round_blocks<NV>(pb, W.data() + std::size_t(pb) * (p - p0), 1, out);
      scol.push_back(col[p]);
    }
    srow.push_back(int(scol.size()));
  }
  return -1;
}

// --- the real factorization (σ = 0) of 5×5 blocks into real bfloat16 storage ---
// The work row in float, each block as float_slot's layout (a(0..3, n) at
// 4n, a(4, n) at 20 + n: J's float values as they are); the stored blocks
// in row5_real's layout (real_at). The same steps, drops and bookkeeping as
// factor_rows (the two streams, the kept blocks compacted), with real
// arithmetic: a quarter of the multiply-adds of the complex one, whose
// imaginary parts would all be zero.
constexpr int real_at(int m, int n) {
  return m < 4 && n < 4 ? (n < 2 ? 2 * (4 * n + m) : 2 * (4 * (n - 2) + m) + 1)
         : m < 4        ? 16 + m
         : n < 4        ? 20 + n
                        : 24;
}
struct RealTable {
  int at[25]; // stored place of work-layout position e (float_slot order)
  constexpr RealTable() : at() {
    for (int n = 0; n < 5; ++n)
      for (int m = 0; m < 5; ++m) at[m < 4 ? 4 * n + m : 20 + n] = real_at(m, n);
  }
};
constexpr RealTable kRealAt;

// C = A B (Sub false) or C −= A B (Sub true): A, C work-row blocks, B a stored real block
template <bool Sub> SDEU_INLINE void real_times(const float *A, const Bf16 *B, float *C) {
  simd::v4f a[5];
  float a4[5];
  for (int k = 0; k < 5; ++k) std::memcpy(&a[k], A + 4 * k, sizeof a[k]), a4[k] = A[20 + k];
#pragma GCC unroll 5
  for (int n = 0; n < 5; ++n) {
    simd::v4f c = {};
    float c4 = 0.0f;
#pragma GCC unroll 5
    for (int k = 0; k < 5; ++k) {
      const float b = bf16_float(B[kRealAt.at[k < 4 ? 4 * n + k : 20 + n]]);
      c += a[k] * b, c4 += a4[k] * b;
    }
    simd::v4f o;
    std::memcpy(&o, C + 4 * n, sizeof o);
    if constexpr (Sub) o -= c, C[20 + n] -= c4;
    else o = c, C[20 + n] = c4;
    std::memcpy(C + 4 * n, &o, sizeof o);
  }
}

// in place inverse of a real 5×5 block (float_slot layout) by Gauss–Jordan
// with partial pivoting in double; false when singular (invert_block's test)
SDEU_INLINE bool invert_real5(float *w) {
  double M[25], I[25] = {};
  for (int m = 0; m < 5; ++m)
    for (int n = 0; n < 5; ++n) M[5 * m + n] = w[m < 4 ? 4 * n + m : 20 + n];
  for (int i = 0; i < 5; ++i) I[6 * i] = 1.0;
  double scale = 0.0;
  for (double v : M) scale = std::max(scale, std::abs(v));
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  for (int c = 0; c < 5; ++c) {
    int p = c;
    for (int r = c + 1; r < 5; ++r)
      if (std::abs(M[5 * r + c]) > std::abs(M[5 * p + c])) p = r;
    if (!(std::abs(M[5 * p + c]) > 1e-14 * scale)) return false;
    if (p != c)
      for (int k = 0; k < 5; ++k) std::swap(M[5 * p + k], M[5 * c + k]), std::swap(I[5 * p + k], I[5 * c + k]);
    const double inv = 1.0 / M[5 * c + c];
    for (int k = 0; k < 5; ++k) M[5 * c + k] *= inv, I[5 * c + k] *= inv;
    for (int r = 0; r < 5; ++r) {
      if (r == c) continue;
      const double f = M[5 * r + c];
      if (f == 0.0) continue;
      for (int k = 0; k < 5; ++k) M[5 * r + k] -= f * M[5 * c + k], I[5 * r + k] -= f * I[5 * c + k];
    }
  }
  for (int m = 0; m < 5; ++m)
    for (int n = 0; n < 5; ++n) w[m < 4 ? 4 * n + m : 20 + n] = float(I[5 * m + n]);
  return true;
}

SDEU_MULTIVERSION int factor_rows_real5(std::size_t n, const std::vector<int> &row, const std::vector<int> &col,
                                        const std::vector<int> &diag, const std::vector<int> &perm, const BlockCsr &Jp,
                                        const float *hi, const int *lump, const int *at, const std::vector<double> &volume,
                                        double real_shift, double relax, double drop, const char *fill,
                                        std::vector<int> &srow, std::vector<int> &scol, std::vector<int> &sdiag,
                                        std::ptrdiff_t *loff, std::ptrdiff_t *duoff, std::ptrdiff_t total_l, Bf16 *F) {
  constexpr int pb = 25; // values of a real block
  std::ptrdiff_t nl_kept = 0, ndu_kept = 0;
  std::vector<int> pos(n, -1);
  std::vector<float> W, L(pb), dropped(pb);
  std::vector<char> keep;
  srow.assign(1, 0);
  scol.clear();
  scol.reserve(col.size());
  sdiag.assign(n, -1);
  const auto round_into = [](const float *w, Bf16 *out) {
    for (int e = 0; e < pb; ++e) out[kRealAt.at[e]] = Bf16(double(w[e]));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int p0 = row[i], p1 = row[i + 1], len = p1 - p0;
    W.assign(std::size_t(pb) * len, 0.0f);
    keep.assign(len, 1);
    for (int p = p0; p < p1; ++p) pos[col[p]] = p - p0;
    for (int k = Jp.row[perm[i]]; k < Jp.row[perm[i] + 1]; ++k) { // the row's blocks, each to its position
      float *w = W.data() + std::size_t(pb) * (at[lump ? lump[k] : k] - p0);
      if (hi) {
        const float *h = hi + std::size_t(k) * pb;
        for (int e = 0; e < pb; ++e) w[e] += h[e];
        continue;
      }
      const double *a = Jp.block(k);
      for (int c = 0; c < 5; ++c)
        for (int m = 0; m < 5; ++m) w[float_slot(5, m, c)] += float(a[c * 5 + m]);
    }
    float *Wd = W.data() + std::size_t(pb) * (diag[i] - p0);
    if (relax != 0.0) std::fill(dropped.begin(), dropped.end(), 0.0f);
    for (int m = 0; m < 5; ++m) Wd[float_slot(5, m, m)] += float(real_shift * volume[perm[i]]);
    double drop2 = 0.0;
    if (drop > 0.0) drop2 = squared_norm(Wd, pb) * drop * drop;
    const auto small = [&](int p) {
      return drop2 != 0.0 && fill[p] && squared_norm(W.data() + std::size_t(pb) * (p - p0), pb) < drop2;
    };
    for (int p = p0; p < diag[i]; ++p) { // L part, ascending columns k < i
      if (small(p)) {
        keep[p - p0] = 0;
        continue;
      }
      const int k = col[p];
      float *Wp = W.data() + std::size_t(pb) * (p - p0);
      real_times<false>(Wp, F + std::size_t(pb) * std::size_t(sdiag[k] + duoff[k]), L.data()); // L_ik = W_ik U_kk⁻¹
      std::copy(L.begin(), L.end(), Wp);
      for (int q = sdiag[k] + 1; q < srow[k + 1]; ++q) { // the kept U blocks of row k
        const int j = pos[scol[q]];
        const Bf16 *U = F + std::size_t(pb) * std::size_t(q + duoff[k]);
        if (j >= 0) real_times<true>(L.data(), U, W.data() + std::size_t(pb) * j);
        else if (relax != 0.0) real_times<true>(L.data(), U, dropped.data());
      }
    }
    if (relax != 0.0)
      for (int e = 0; e < pb; ++e) Wd[e] += float(relax) * dropped[e];
    if (drop2 > 0.0)
      for (int p = diag[i] + 1; p < p1; ++p) keep[p - p0] = !small(p);
    if (!invert_real5(Wd)) return perm[i];
    const int s0 = int(scol.size());
    int kl = 0;
    for (int p = p0; p < diag[i]; ++p) kl += keep[p - p0];
    sdiag[i] = s0 + kl; // the diagonal block is never fill, always kept
    loff[i] = nl_kept - s0, duoff[i] = total_l + ndu_kept - sdiag[i];
    for (int p = p0; p < p1; ++p) { // the kept blocks rounded into storage
      pos[col[p]] = -1;
      if (!keep[p - p0]) continue;
      Bf16 *out = p < diag[i] ? F + std::size_t(pb) * std::size_t(nl_kept++)
                              : F + std::size_t(pb) * std::size_t(total_l + ndu_kept++);
      round_into(W.data() + std::size_t(pb) * (p - p0), out);
      scol.push_back(col[p]);
    }
    srow.push_back(int(scol.size()));
  }
  return -1;
}

// The 5×5 reduced-precision solves prefetch the factor blocks of the row
// kAhead rows ahead (and, going down, that row's right-hand side, gathered
// through the ordering's permutation): each sweep reads only its half of a
// row's blocks (L going down, the diagonal and U going up), so with the
// rows stored whole the stream had a gap per row that the hardware
// prefetcher did not bridge, and the first load of each block missed the
// cache (perf annotate: a quarter of the samples). Since then the factors
// without dropping are stored as two streams (analyse(): L of all rows,
// then D U of all rows), which took the LANN PCApply a further 45 -> 35 ms
// (two alternating pairs, bench/results/lann_ratio.md). Measured with the
// rows stored whole (bench_core_blocks 160 32 40, bfloat16, natural order):
// 1 right-hand side 14.4 -> 9.5 ns per block, 2: 16 -> 7.3 ns per block and
// right-hand side; 2, 3, 5 and 8 rows ahead within noise of 4; on the LANN
// wing (RCM order) 8 and 16 no better than 4, whose PCApply is 68 -> 48 ms
// (bench/results/lann_kernels.md). With the two streams, the prefetch on
// against off (the same bench, two alternating pairs): float factors 8.1 /
// 8.5 against 12.2 / 13.0 ns per block, bfloat16 7.1 / 7.1 against 7.1 /
// 7.0 (1 right-hand side) and 6.3 / 6.4 against 5.7 / 5.8 (2): then it paid
// for float factors only. With the paired bfloat16 blocks (row5_paired) it
// pays again: 5.65 / 5.98 / 5.65 against 6.68 / 6.68 / 7.13 ns a block (1
// right-hand side, three alternating pairs).
constexpr std::size_t kAhead = 4;

// the solves' arithmetic: double for double factors, float otherwise
template <class S> using SolveReal = std::conditional_t<std::is_same_v<S, double>, double, float>;

// (LU)⁻¹ for nrhs right-hand sides at once: y is the planar work vector,
// [cell][rhs][re nv, im nv]
template <int NV, class S, class W = SolveReal<S>, bool Real = false>
SDEU_MULTIVERSION void solve_rows(int nvr, std::size_t n, const std::vector<int> &row, const std::vector<int> &col,
                                  const std::vector<int> &diag, const std::vector<int> &perm, const S *F,
                                  const std::ptrdiff_t *loff, const std::ptrdiff_t *duoff, const cd *const *b,
                                  int nrhs, W *y, cd *const *x) {
  const int nv = NV ? NV : nvr, nb2 = nv * nv;
  // per cell and right-hand side: re parts at [0, nv), im parts from `io`
  // (the 5×5 float kernel's padded layout, row5)
  constexpr bool padded = NV == 5 && std::is_same_v<W, float>;
  constexpr bool paired = paired_layout<NV, S>(); // [Re 0..3, Im 0..3, Re 4, Im 4, 0 × 6] (row5_paired)
  const int io = padded ? 8 : nv;
  const auto re_at = [&](int m) { return paired ? (m < 4 ? m : 8) : m; };
  const auto im_at = [&](int m) { return paired ? (m < 4 ? 4 + m : 9) : io + m; };
  const std::size_t stride = padded ? kPad5 : 2 * std::size_t(nv), cell = stride * nrhs;
  // values per stored 5×5 block: real ones (row5_real) or complex
  static_assert(!Real || paired, "real factors: 5×5 bfloat16 blocks");
  constexpr std::size_t B5 = Real ? kRealBlock5 : 50;
  for (std::size_t i = 0; i < n; ++i) { // L y = P b (unit lower)
    W *yi = y + cell * i;
    if constexpr (NV == 5 && !std::is_same_v<S, double>)
      if (i + kAhead < n) {
        const std::size_t a = i + kAhead;
        const std::ptrdiff_t sh = loff ? loff[a] : 0;
        // (the real factors' stream, half as dense, without: on the LANN
        // wing an application took 17.7-17.8 ms with the prefetch, 15.5-16.1
        // ms without; without the right-hand side's as well 17.5-18.0 ms;
        // bench/patches/real_prefetch_hook.diff)
        if constexpr (!Real) simd::prefetch_lines(F + B5 * std::size_t(row[a] + sh), F + B5 * std::size_t(diag[a] + sh));
        for (int r = 0; r < nrhs; ++r) simd::prefetch_lines(b[r] + 5 * std::size_t(perm[a]), b[r] + 5 * std::size_t(perm[a]) + 5);
      }
    for (int r = 0; r < nrhs; ++r) {
      const cd *bi = b[r] + std::size_t(nv) * perm[i];
      W *z = yi + stride * r;
      if constexpr (padded) std::fill(z, z + kPad5, 0.0f);
      for (int m = 0; m < nv; ++m) z[re_at(m)] = W(bi[m].real()), z[im_at(m)] = W(bi[m].imag());
    }
    const std::ptrdiff_t sl = loff ? loff[i] : 0; // row i's L blocks are stored at p + sl
    if constexpr (Real)
      row5_real<false>(F + B5 * std::size_t(row[i] + sl), col.data() + row[i], 0, diag[i] - row[i], y, cell, yi, nrhs, stride);
    else if constexpr (paired)
      row5_paired<false>(F + 50 * std::size_t(row[i] + sl), col.data() + row[i], 0, diag[i] - row[i], y, cell, yi, nrhs, stride);
    else if constexpr (NV == 5)
      row5<false>(F + 50 * std::size_t(row[i] + sl), col.data() + row[i], 0, diag[i] - row[i], y, cell, yi, nrhs, stride);
    else
      for (int p = row[i]; p < diag[i]; ++p) {
        if constexpr (NV == 4) sub4(F + 2 * std::size_t(nb2) * std::size_t(p + sl), y + cell * col[p], yi, nrhs, stride);
        else sub_n(nv, F + 2 * std::size_t(nb2) * std::size_t(p + sl), y + cell * col[p], yi, nrhs, stride);
      }
  }
  for (std::size_t i = n; i-- > 0;) { // U x = y, the diagonal blocks stored inverted
    W *yi = y + cell * i;
    if constexpr (NV == 5 && !std::is_same_v<S, double>)
      if (i >= kAhead) {
        const std::size_t a = i - kAhead;
        const std::ptrdiff_t sh = duoff ? duoff[a] : 0;
        if constexpr (!Real) simd::prefetch_lines(F + B5 * std::size_t(diag[a] + sh), F + B5 * std::size_t(row[a + 1] + sh));
      }
    const std::ptrdiff_t su = duoff ? duoff[i] : 0; // row i's diagonal and U blocks are stored at p + su
    if constexpr (NV == 5) {
      const S *Fd = F + B5 * std::size_t(diag[i] + su);
      const int *cd0 = col.data() + diag[i], nu = row[i + 1] - diag[i];
      if constexpr (Real) {
        row5_real<false, true>(Fd, cd0, 1, nu, y, cell, yi, nrhs, stride);
        row5_real<true>(Fd, cd0, 0, 1, y, cell, yi, nrhs, stride);
        continue;
      }
      if constexpr (paired) {
        row5_paired<false, true>(Fd, cd0, 1, nu, y, cell, yi, nrhs, stride);
        row5_paired<true>(Fd, cd0, 0, 1, y, cell, yi, nrhs, stride);
        continue;
      }
      if constexpr (std::is_same_v<W, float>) row5<false, S>(Fd, cd0, 1, nu, y, cell, yi, nrhs, stride);
      else row5<false, true>(Fd, cd0, 1, nu, y, cell, yi, nrhs, stride);
      row5<true>(Fd, cd0, 0, 1, y, cell, yi, nrhs, stride);
      continue;
    }
    for (int p = row[i + 1] - 1; p > diag[i]; --p) { // descending: cell i + 1 last (row5)
      if constexpr (NV == 4) sub4(F + 2 * std::size_t(nb2) * std::size_t(p + su), y + cell * col[p], yi, nrhs, stride);
      else sub_n(nv, F + 2 * std::size_t(nb2) * std::size_t(p + su), y + cell * col[p], yi, nrhs, stride);
    }
    if constexpr (NV == 4) diag4(F + 2 * std::size_t(nb2) * std::size_t(diag[i] + su), yi, nrhs, stride);
    else diag_n(nv, F + 2 * std::size_t(nb2) * std::size_t(diag[i] + su), yi, nrhs, stride);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int r = 0; r < nrhs; ++r) {
      cd *xi = x[r] + std::size_t(nv) * perm[i];
      const W *yi = y + cell * i + stride * r;
      for (int m = 0; m < nv; ++m) xi[m] = cd(yi[re_at(m)], yi[im_at(m)]);
    }
}

} // namespace

void BlockIlu::analyse(const BlockCsr &Jp, int levels, const std::vector<int> &perm, IluStorage storage) {
  if (levels < 0) throw std::runtime_error("block ILU: negative fill level " + std::to_string(levels));
  real_ = false; // no factors yet
  if (Jp.nv < 1 || Jp.nv > 8) throw std::runtime_error("block ILU: block size " + std::to_string(Jp.nv) + " not in 1..8");
  nv_ = Jp.nv;
  n_ = Jp.rows();
  levels_ = levels;
  storage_ = storage;
  perm_ = perm;
  if (perm_.empty()) {
    perm_.resize(n_);
    std::iota(perm_.begin(), perm_.end(), 0);
  }
  if (perm_.size() != n_) throw std::runtime_error("block ILU: ordering of the wrong size");
  iperm_.assign(n_, -1);
  for (std::size_t i = 0; i < n_; ++i) {
    if (perm_[i] < 0 || std::size_t(perm_[i]) >= n_ || iperm_[perm_[i]] >= 0)
      throw std::runtime_error("block ILU: the ordering is not a permutation");
    iperm_[perm_[i]] = int(i);
  }

  // level-of-fill ILU(k): row i of the factor is row i of P plus the fill
  // (i, j) from every eliminated k < i with lev(i,k) + lev(k,j) + 1 ≤ levels;
  // the row is kept as a sorted linked list over column indices.
  const int END = int(n_);
  std::vector<int> next(n_ + 1), lev(n_), mark(n_, -1), srcidx(n_, -1), levs;
  row_.assign(1, 0);
  col_.clear();
  fill_.clear();
  srow_.clear(), scol_.clear(), sdiag_.clear();
  diag_.assign(n_, -1);
  at_.assign(Jp.col.size(), -1);
  std::vector<std::pair<int, int>> orig;
  for (std::size_t i = 0; i < n_; ++i) {
    const int old = perm_[i];
    orig.clear();
    for (int k = Jp.row[old]; k < Jp.row[old + 1]; ++k) orig.emplace_back(iperm_[Jp.col[k]], k);
    bool has_diag = false;
    for (const auto &o : orig) has_diag |= o.first == int(i);
    if (!has_diag) orig.emplace_back(int(i), -1);
    std::sort(orig.begin(), orig.end());
    int head = orig[0].first;
    for (std::size_t a = 0; a < orig.size(); ++a) {
      const int c = orig[a].first;
      next[c] = a + 1 < orig.size() ? orig[a + 1].first : END;
      lev[c] = 0;
      mark[c] = int(i);
      srcidx[c] = orig[a].second;
    }
    for (int k = head; k < int(i); k = next[k]) {
      if (lev[k] >= levels) continue; // any fill through k would exceed the level
      int prev = k;
      for (int q = diag_[k] + 1; q < row_[k + 1]; ++q) {
        const int j = col_[q], nl = lev[k] + levs[q] + 1;
        if (nl > levels) continue;
        if (mark[j] == int(i)) {
          lev[j] = std::min(lev[j], nl);
        } else {
          while (next[prev] < j) prev = next[prev];
          next[j] = next[prev];
          next[prev] = j;
          mark[j] = int(i);
          lev[j] = nl;
          srcidx[j] = -1;
        }
        prev = j;
      }
    }
    for (int c = head; c != END; c = next[c]) {
      if (c == int(i)) diag_[i] = int(col_.size());
      col_.push_back(c);
      levs.push_back(lev[c]);
      fill_.push_back(lev[c] > 0);
      if (srcidx[c] >= 0) at_[srcidx[c]] = int(col_.size()) - 1;
    }
    row_.push_back(int(col_.size()));
  }
  // Storage of 5×5 factors (factor()): the kept L blocks of all rows first,
  // row after row, then from block total_l_ (the pattern's L count) the
  // kept diagonal and U blocks of all rows. Each sweep of the solves then
  // reads one contiguous stream (going down the L part, up the D U part)
  // instead of every other half-row of one, and the hardware prefetcher
  // follows it; with dropping as well, the dropped blocks leaving no gaps
  // in either stream (only the tail of each part, never touched). Kept block
  // p of row i is stored at p + loff_[i] (L) or p + duoff_[i] (D, U).
  loff_.assign(n_, 0), duoff_.assign(n_, 0);
  total_l_ = 0;
  for (std::size_t i = 0; i < n_; ++i) total_l_ += diag_[i] - row_[i];
  const std::size_t values = 2 * std::size_t(nv_) * nv_ * col_.size(); // planar: re and im
  // allocated, not written: factor() writes the kept blocks, and the pages
  // of dropped ones are never touched (a fresh page costs its zeroing by the
  // kernel, on this VM about as much as a pass of the solves over it); the
  // overread past the last block zeroed
  f32_.clear();
  f64_.clear();
  f16_.clear();
  switch (storage_) {
  case IluStorage::Double: f64_.resize(values + kOverread); break;
  case IluStorage::Single: f32_.resize(values + kOverread); break;
  case IluStorage::Half: f16_.resize(values + kOverread); break;
  }
  auto zero_tail = [](auto &v) {
    if (!v.empty()) std::fill(v.end() - kOverread, v.end(), typename std::decay_t<decltype(v)>::value_type(0.0));
  };
  zero_tail(f32_), zero_tail(f64_), zero_tail(f16_);
}

void BlockIlu::factor(const BlockCsr &Jp, const std::vector<double> &volume, double sigma, double real_shift) {
  if (Jp.val.size() != Jp.col.size() * std::size_t(Jp.nv) * Jp.nv)
    throw std::runtime_error("block ILU: factor() on a matrix without values");
  factor_any(Jp, nullptr, nullptr, nullptr, volume, sigma, real_shift);
}

void BlockIlu::factor(const BlockCsr &A, const std::vector<int> &lump, const std::vector<double> &volume,
                      double sigma, double real_shift) {
  if (A.val.size() != A.col.size() * std::size_t(A.nv) * A.nv)
    throw std::runtime_error("block ILU: factor() on a matrix without values");
  factor_any(A, nullptr, nullptr, &lump, volume, sigma, real_shift);
}

void BlockIlu::factor(const BlockCsr &A, const float *hi, const Bf16 *lo, const std::vector<int> *lump,
                      const std::vector<double> &volume, double sigma, double real_shift) {
  if (!hi) throw std::runtime_error("block ILU: factor() from float values without them");
  factor_any(A, hi, lo, lump, volume, sigma, real_shift);
}

void BlockIlu::factor_any(const BlockCsr &Jp, const float *hi, const Bf16 *rlo, const std::vector<int> *lump,
                          const std::vector<double> &volume, double sigma, double real_shift) {
  if (Jp.rows() != n_ || Jp.nv != nv_ || volume.size() != n_)
    throw std::runtime_error("block ILU: factor() on a matrix other than the analysed one");
  if (!lump && Jp.col.size() != at_.size())
    throw std::runtime_error("block ILU: factor() on a matrix other than the analysed one");
  if (lump) {
    if (lump->size() != Jp.col.size()) throw std::runtime_error("block ILU: a lumping map of the wrong size");
    for (std::size_t r = 0; r < Jp.rows(); ++r) // each block into an entry of its own row
      for (int k = Jp.row[r]; k < Jp.row[r + 1]; ++k) {
        const int t = (*lump)[k];
        const int p = t < 0 || std::size_t(t) >= at_.size() ? -1 : at_[t];
        if (p < row_[iperm_[r]] || p >= row_[iperm_[r] + 1])
          throw std::runtime_error("block ILU: a lumping map into entries outside the analysed pattern's row " +
                                   std::to_string(r));
      }
  }
  const int *lp = lump ? lump->data() : nullptr;
  // each sweep's kept blocks get a stream of their own (with dropping too):
  // for 5×5 blocks (3D) only; the 2D 4×4 solve, whose factors mostly stay in cache, measured 4 % slower
  // with it (bench_core_blocks, 4.00 -> 4.17 ns a block)
  split_ = nv_ == 5;
  std::ptrdiff_t *lo = split_ ? loff_.data() : nullptr, *du = split_ ? duoff_.data() : nullptr;
  auto run = [&](auto *F) {
    using S = std::remove_pointer_t<decltype(F)>;
    const char *fl = fill_.data();
    switch (nv_) {
    case 4: return factor_rows<4, S>(nv_, n_, row_, col_, diag_, perm_, Jp, hi, rlo, lp, at_.data(), volume, sigma, real_shift, relax_, drop_, fl, srow_, scol_, sdiag_, lo, du, total_l_, F);
    case 5: return factor_rows<5, S>(nv_, n_, row_, col_, diag_, perm_, Jp, hi, rlo, lp, at_.data(), volume, sigma, real_shift, relax_, drop_, fl, srow_, scol_, sdiag_, lo, du, total_l_, F);
    default: return factor_rows<0, S>(nv_, n_, row_, col_, diag_, perm_, Jp, hi, rlo, lp, at_.data(), volume, sigma, real_shift, relax_, drop_, fl, srow_, scol_, sdiag_, lo, du, total_l_, F);
    }
  };
  // σ = 0 with 5×5 bfloat16 factors: every value of the factorization is
  // real (J, the lumping, ρV, the relaxation), factored in real arithmetic
  // and stored as real blocks (factor_rows_real5, solved by row5_real)
  const bool real = sigma == 0.0 && nv_ == 5 && storage_ == IluStorage::Half && split_;
  real_ = false;
  const int bad = real ? factor_rows_real5(n_, row_, col_, diag_, perm_, Jp, hi, lp, at_.data(), volume, real_shift, relax_,
                                           drop_, fill_.data(), srow_, scol_, sdiag_, lo, du, total_l_, f16_.data())
                  : storage_ == IluStorage::Single ? run(f32_.data())
                  : storage_ == IluStorage::Half   ? run(f16_.data())
                                                   : run(f64_.data());
  if (bad >= 0) {
    srow_.clear(), scol_.clear(), sdiag_.clear(); // no factors to solve with
    throw std::runtime_error("block ILU: singular pivot block at row " + std::to_string(bad) +
                             " (a zero or non-finite diagonal of the preconditioning matrix)");
  }
  real_ = real;
}

void BlockIlu::solve(const std::complex<double> *b, std::complex<double> *x) const { solve(&b, &x, 1); }

void BlockIlu::solve(const std::complex<double> *const *b, std::complex<double> *const *x, int nrhs) const {
  if (nrhs < 1) return;
  const std::size_t per_cell = storage_ != IluStorage::Double && nv_ == 5 ? kPad5 : 2 * std::size_t(nv_);
  const std::size_t need = n_ * per_cell * std::size_t(nrhs);
  auto run = [&](const auto *F) {
    using S = std::remove_const_t<std::remove_pointer_t<decltype(F)>>;
    using W = SolveReal<S>;
    auto &work = [this]() -> std::vector<W> & {
      if constexpr (std::is_same_v<W, double>) return work_;
      else return work32_;
    }();
    if (work.size() < need + kOverread) work.resize(need + kOverread);
    if (scol_.empty()) throw std::runtime_error("block ILU: solve() before a successful factor()");
    const std::vector<int> &R = srow_, &C = scol_, &Dg = sdiag_; // the kept blocks
    const std::ptrdiff_t *lo = split_ ? loff_.data() : nullptr, *du = split_ ? duoff_.data() : nullptr;
    if constexpr (std::is_same_v<S, Bf16>)
      if (real_) { // factor_rows_real5 blocks
        solve_rows<5, S, W, true>(nv_, n_, R, C, Dg, perm_, F, lo, du, b, nrhs, work.data(), x);
        return;
      }
    switch (nv_) {
    case 4: solve_rows<4, S>(nv_, n_, R, C, Dg, perm_, F, lo, du, b, nrhs, work.data(), x); break;
    case 5: solve_rows<5, S>(nv_, n_, R, C, Dg, perm_, F, lo, du, b, nrhs, work.data(), x); break;
    default: solve_rows<0, S>(nv_, n_, R, C, Dg, perm_, F, lo, du, b, nrhs, work.data(), x);
    }
  };
  switch (storage_) {
  case IluStorage::Double: run(static_cast<const double *>(f64_.data())); break;
  case IluStorage::Single: run(static_cast<const float *>(f32_.data())); break;
  case IluStorage::Half: run(static_cast<const Bf16 *>(f16_.data())); break;
  }
}

std::size_t BlockIlu::bytes() const { // of what the solves read: the kept blocks and their pattern
  const std::size_t values = (real_ ? 1 : 2) * std::size_t(nv_) * nv_ * blocks();
  const std::size_t S = storage_ == IluStorage::Double ? sizeof(double) : storage_ == IluStorage::Single ? sizeof(float) : sizeof(Bf16);
  return values * S + (blocks() + n_ + 1 + n_) * sizeof(int);
}

} // namespace sdeu
