#include "precond/block_ilu.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>
#include <stdexcept>
#include <string>

namespace sdeu {

namespace {

using cd = std::complex<double>;

// The factorization and the solves are compiled twice, for x86-64-v3
// (AVX2, FMA) and the baseline, and the loader picks what the CPU runs
// (GCC function multiversioning): twice as fast where AVX2 exists, and
// still correct where not.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SDEU_MULTIVERSION __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SDEU_MULTIVERSION
#endif

// A block is stored column-major, a(m, n) at [n·nv + m], as S (complex float
// or double); vectors and work blocks are complex double. This file is
// compiled with -fcx-limited-range: complex products are the plain formula,
// without the C99 Annex G inf/nan recovery (a library call per product),
// which the finite factors never need.

// y −= A x
template <int NV, class S> inline void block_mult_sub(int nvr, const S *a, const cd *x, cd *y) {
  const int nv = NV ? NV : nvr;
  cd t[8];
  for (int m = 0; m < nv; ++m) t[m] = y[m];
  for (int n = 0; n < nv; ++n) {
    const cd xn = x[n];
    for (int m = 0; m < nv; ++m) t[m] -= cd(a[n * nv + m]) * xn;
  }
  for (int m = 0; m < nv; ++m) y[m] = t[m];
}

// y = A x
template <int NV, class S> inline void block_mult(int nvr, const S *a, const cd *x, cd *y) {
  const int nv = NV ? NV : nvr;
  cd t[8];
  for (int m = 0; m < nv; ++m) t[m] = 0.0;
  for (int n = 0; n < nv; ++n) {
    const cd xn = x[n];
    for (int m = 0; m < nv; ++m) t[m] += cd(a[n * nv + m]) * xn;
  }
  for (int m = 0; m < nv; ++m) y[m] = t[m];
}

// C = A B (C, A double; B storage)
template <int NV, class S> inline void block_times(int nvr, const cd *A, const S *B, cd *C) {
  const int nv = NV ? NV : nvr;
  for (int n = 0; n < nv; ++n) {
    cd *c = C + n * nv;
    for (int m = 0; m < nv; ++m) c[m] = 0.0;
    for (int k = 0; k < nv; ++k) {
      const cd b = cd(B[n * nv + k]);
      const cd *a = A + k * nv;
      for (int m = 0; m < nv; ++m) c[m] += a[m] * b;
    }
  }
}

// C −= A B (C, A double; B storage)
template <int NV, class S> inline void block_times_sub(int nvr, const cd *A, const S *B, cd *C) {
  const int nv = NV ? NV : nvr;
  for (int n = 0; n < nv; ++n) {
    cd *c = C + n * nv;
    for (int k = 0; k < nv; ++k) {
      const cd b = cd(B[n * nv + k]);
      const cd *a = A + k * nv;
      for (int m = 0; m < nv; ++m) c[m] -= a[m] * b;
    }
  }
}

// in place inverse of a complex nv×nv block by Gauss–Jordan with partial
// pivoting; false when singular (no usable pivot)
bool invert_block(int nv, std::complex<double> *A) {
  std::vector<std::complex<double>> M(A, A + nv * nv), I(nv * nv, 0.0);
  for (int i = 0; i < nv; ++i) I[i * nv + i] = 1.0;
  double scale = 0.0;
  for (const auto &z : M) scale = std::max(scale, std::abs(z));
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  for (int c = 0; c < nv; ++c) {
    int p = c;
    for (int r = c + 1; r < nv; ++r)
      if (std::abs(M[r * nv + c]) > std::abs(M[p * nv + c])) p = r;
    if (!(std::abs(M[p * nv + c]) > 1e-14 * scale)) return false;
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

// returns the (original) block row of a singular pivot, or −1; no exception
// leaves a multiversioned function (with GCC 12, one thrown through a target_clones function ended the program)
template <int NV, class S>
SDEU_MULTIVERSION int factor_rows(int nvr, std::size_t n, const std::vector<int> &row, const std::vector<int> &col,
                 const std::vector<int> &diag, const std::vector<int> &src, const std::vector<int> &perm,
                 const BlockCsr &Jp, const std::vector<double> &volume, double sigma, S *F) {
  const int nv = NV ? NV : nvr, nb2 = nv * nv;
  std::vector<int> pos(n, -1);
  std::vector<cd> W, L(nb2), D(nb2);
  for (std::size_t i = 0; i < n; ++i) {
    const int p0 = row[i], p1 = row[i + 1], len = p1 - p0;
    W.assign(std::size_t(nb2) * len, 0.0);
    for (int p = p0; p < p1; ++p) {
      pos[col[p]] = p - p0;
      if (src[p] >= 0) {
        const double *a = Jp.block(src[p]); // row-major real
        cd *w = W.data() + std::size_t(nb2) * (p - p0);
        for (int m = 0; m < nv; ++m)
          for (int k = 0; k < nv; ++k) w[k * nv + m] = a[m * nv + k];
      }
    }
    cd *Wd = W.data() + std::size_t(nb2) * (diag[i] - p0);
    for (int m = 0; m < nv; ++m) Wd[m * nv + m] += cd(0.0, sigma * volume[perm[i]]);
    for (int p = p0; p < diag[i]; ++p) { // L part, ascending columns k < i
      const int k = col[p];
      cd *Wp = W.data() + std::size_t(nb2) * (p - p0);
      block_times<NV, S>(nv, Wp, F + std::size_t(nb2) * diag[k], L.data()); // L_ik = W_ik U_kk⁻¹
      std::copy(L.begin(), L.end(), Wp);
      for (int q = diag[k] + 1; q < row[k + 1]; ++q) {
        const int j = pos[col[q]];
        if (j >= 0) block_times_sub<NV, S>(nv, L.data(), F + std::size_t(nb2) * q, W.data() + std::size_t(nb2) * j);
      }
    }
    for (int m = 0; m < nv; ++m) // row-major for the inversion
      for (int k = 0; k < nv; ++k) D[m * nv + k] = Wd[k * nv + m];
    if (!invert_block(nv, D.data())) return perm[i];
    for (int m = 0; m < nv; ++m)
      for (int k = 0; k < nv; ++k) Wd[k * nv + m] = D[m * nv + k];
    S *out = F + std::size_t(nb2) * p0;
    for (std::size_t e = 0; e < W.size(); ++e) out[e] = S(W[e]);
    for (int p = p0; p < p1; ++p) pos[col[p]] = -1;
  }
  return -1;
}

template <int NV, class S>
SDEU_MULTIVERSION void solve_rows(int nvr, std::size_t n, const std::vector<int> &row, const std::vector<int> &col,
                const std::vector<int> &diag, const std::vector<int> &perm, const S *F, const cd *b, cd *y, cd *x) {
  const int nv = NV ? NV : nvr, nb2 = nv * nv;
  for (std::size_t i = 0; i < n; ++i) { // L y = P b (unit lower)
    cd *yi = y + std::size_t(nv) * i;
    const cd *bi = b + std::size_t(nv) * perm[i];
    for (int m = 0; m < nv; ++m) yi[m] = bi[m];
    for (int p = row[i]; p < diag[i]; ++p)
      block_mult_sub<NV, S>(nv, F + std::size_t(nb2) * p, y + std::size_t(nv) * col[p], yi);
  }
  cd t[8];
  for (std::size_t i = n; i-- > 0;) { // U x = y, the diagonal blocks stored inverted
    cd *yi = y + std::size_t(nv) * i;
    for (int p = diag[i] + 1; p < row[i + 1]; ++p)
      block_mult_sub<NV, S>(nv, F + std::size_t(nb2) * p, y + std::size_t(nv) * col[p], yi);
    block_mult<NV, S>(nv, F + std::size_t(nb2) * diag[i], yi, t);
    for (int m = 0; m < nv; ++m) yi[m] = t[m];
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int m = 0; m < nv; ++m) x[std::size_t(nv) * perm[i] + m] = y[std::size_t(nv) * i + m];
}

} // namespace

void BlockIlu::analyse(const BlockCsr &Jp, int levels, const std::vector<int> &perm, bool single_precision) {
  if (levels < 0) throw std::runtime_error("block ILU: negative fill level " + std::to_string(levels));
  if (Jp.nv < 1 || Jp.nv > 8) throw std::runtime_error("block ILU: block size " + std::to_string(Jp.nv) + " not in 1..8");
  nv_ = Jp.nv;
  n_ = Jp.rows();
  levels_ = levels;
  single_ = single_precision;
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
  diag_.assign(n_, -1);
  src_.clear();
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
      src_.push_back(srcidx[c]);
    }
    row_.push_back(int(col_.size()));
  }
  const std::size_t values = std::size_t(nv_) * nv_ * col_.size();
  f32_.clear();
  f64_.clear();
  if (single_) f32_.assign(values, 0.0f);
  else f64_.assign(values, 0.0);
  work_.assign(n_ * nv_, 0.0);
}

void BlockIlu::factor(const BlockCsr &Jp, const std::vector<double> &volume, double sigma) {
  if (Jp.rows() != n_ || Jp.nv != nv_ || volume.size() != n_)
    throw std::runtime_error("block ILU: factor() on a matrix other than the analysed one");
  auto run = [&](auto *F) {
    using S = std::remove_pointer_t<decltype(F)>;
    switch (nv_) {
    case 4: return factor_rows<4, S>(nv_, n_, row_, col_, diag_, src_, perm_, Jp, volume, sigma, F);
    case 5: return factor_rows<5, S>(nv_, n_, row_, col_, diag_, src_, perm_, Jp, volume, sigma, F);
    default: return factor_rows<0, S>(nv_, n_, row_, col_, diag_, src_, perm_, Jp, volume, sigma, F);
    }
  };
  const int bad = single_ ? run(f32_.data()) : run(f64_.data());
  if (bad >= 0)
    throw std::runtime_error("block ILU: singular pivot block at row " + std::to_string(bad) +
                             " (a zero or non-finite diagonal of the preconditioning matrix)");
}

void BlockIlu::solve(const std::complex<double> *b, std::complex<double> *x) const {
  auto run = [&](const auto *F) {
    using S = std::remove_const_t<std::remove_pointer_t<decltype(F)>>;
    switch (nv_) {
    case 4: solve_rows<4, S>(nv_, n_, row_, col_, diag_, perm_, F, b, work_.data(), x); break;
    case 5: solve_rows<5, S>(nv_, n_, row_, col_, diag_, perm_, F, b, work_.data(), x); break;
    default: solve_rows<0, S>(nv_, n_, row_, col_, diag_, perm_, F, b, work_.data(), x);
    }
  };
  if (single_) run(static_cast<const std::complex<float> *>(f32_.data()));
  else run(static_cast<const std::complex<double> *>(f64_.data()));
}

std::size_t BlockIlu::bytes() const {
  return f32_.size() * sizeof(std::complex<float>) + f64_.size() * sizeof(std::complex<double>) +
         (col_.size() + src_.size() + row_.size() + diag_.size()) * sizeof(int);
}

} // namespace sdeu
