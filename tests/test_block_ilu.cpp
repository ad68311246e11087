// The block ILU(k) of the frequency-domain preconditioner (precond/block_ilu):
// with fill enough for the whole profile it is the exact LU (solves to
// round-off in double storage, to single-precision round-off in float);
// ILU(0) keeps the matrix pattern, ILU(k) adds the level-k fill of a 5-point
// grid; any ordering gives the same exact LU; bad input names the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include <Eigen/Dense>

#include "jacobian/block_product.hpp"
#include "precond/block_ilu.hpp"

using namespace sdeu;
using cplx = std::complex<double>;

namespace {

// 5-point coupling of an ni × nj grid of cells, random nv×nv blocks, the
// diagonal blocks made dominant (as V/Δt or iωV and upwinding make them)
BlockCsr grid_matrix(int ni, int nj, int nv, unsigned seed) {
  BlockCsr J;
  J.nv = nv;
  J.row.push_back(0);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int c = j * ni + i;
      if (j > 0) J.col.push_back(c - ni);
      if (i > 0) J.col.push_back(c - 1);
      J.col.push_back(c);
      if (i < ni - 1) J.col.push_back(c + 1);
      if (j < nj - 1) J.col.push_back(c + ni);
      J.row.push_back(int(J.col.size()));
    }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  J.val.resize(J.col.size() * nv * nv);
  for (std::size_t r = 0; r < J.rows(); ++r)
    for (int k = J.row[r]; k < J.row[r + 1]; ++k)
      for (int m = 0; m < nv; ++m)
        for (int n = 0; n < nv; ++n)
          J.val[(std::size_t(k) * nv + n) * nv + m] = u(rng) + (J.col[k] == int(r) && m == n ? 6.0 : 0.0);
  return J;
}

// ‖(J + iσV) x − b‖ / ‖b‖ for x = ILU⁻¹ b
double residual_of_solve(const BlockIlu &ilu, const BlockCsr &J, const std::vector<double> &V, double sigma) {
  const int nv = J.nv;
  const std::size_t n = J.rows() * nv;
  std::vector<cplx> b(n), x(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = cplx(std::sin(0.7 * i), std::cos(0.3 * i));
  ilu.solve(b.data(), x.data());
  double num = 0, den = 0;
  for (std::size_t r = 0; r < J.rows(); ++r)
    for (int m = 0; m < nv; ++m) {
      cplx y = cplx(0.0, sigma * V[r]) * x[nv * r + m];
      for (int k = J.row[r]; k < J.row[r + 1]; ++k)
        for (int c = 0; c < nv; ++c) y += J.entry(k, m, c) * x[nv * J.col[k] + c];
      num += std::norm(y - b[nv * r + m]);
      den += std::norm(b[nv * r + m]);
    }
  return std::sqrt(num / den);
}

// max |x1 − x2| and max |x1| of the solves of two factorizations for one
// right-hand side b_i = (cos(u i), sin(v i)) of n values
std::pair<double, double> solve_difference(const BlockIlu &a, const BlockIlu &b2, std::size_t n, double u, double v) {
  std::vector<cplx> b(n), x1(n), x2(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = cplx(std::cos(u * i), std::sin(v * i));
  a.solve(b.data(), x1.data());
  b2.solve(b.data(), x2.data());
  double d = 0, s = 0;
  for (std::size_t i = 0; i < n; ++i) d = std::max(d, std::abs(x1[i] - x2[i])), s = std::max(s, std::abs(x1[i]));
  return {d, s};
}

} // namespace

TEST(BlockIlu, FullFillIsTheExactLuInAnyOrdering) {
  for (int nv : {4, 5}) {
  SCOPED_TRACE("block size " + std::to_string(nv));
  const BlockCsr J = grid_matrix(7, 5, nv, 1);
  const std::vector<double> V(J.rows(), 0.3);
  std::vector<int> shuffled(J.rows());
  for (std::size_t i = 0; i < shuffled.size(); ++i) shuffled[i] = int((i * 11) % shuffled.size()); // 11 ⟂ 35
  for (const auto &perm : {std::vector<int>{}, shuffled}) {
    BlockIlu lu;
    lu.analyse(J, 1000, perm, IluStorage::Double);
    lu.factor(J, V, 2.5);
    EXPECT_LT(residual_of_solve(lu, J, V, 2.5), 1e-12);
    // single-precision storage: exact to float round-off, and not better;
    // bfloat16 (8 significant bits) likewise to its round-off
    BlockIlu lu32, lu16;
    lu32.analyse(J, 1000, perm, IluStorage::Single);
    lu32.factor(J, V, 2.5);
    const double r32 = residual_of_solve(lu32, J, V, 2.5);
    EXPECT_LT(r32, 1e-5);
    EXPECT_GT(r32, 1e-10);
    lu16.analyse(J, 1000, perm, IluStorage::Half);
    lu16.factor(J, V, 2.5);
    const double r16 = residual_of_solve(lu16, J, V, 2.5);
    EXPECT_LT(r16, 5e-2);
    EXPECT_GT(r16, 1e-5);
  }
  }
}

TEST(BlockIlu, FillLevels) {
  const BlockCsr J = grid_matrix(9, 6, 5, 2);
  const std::vector<double> V(J.rows(), 1.0);
  BlockIlu ilu0, ilu1, ilu2;
  ilu0.analyse(J, 0, {});
  ilu1.analyse(J, 1, {});
  ilu2.analyse(J, 2, {});
  EXPECT_EQ(ilu0.blocks(), J.col.size()); // no fill
  // natural order on a 5-point grid: level 1 fills (i+1, j−1) and (i−1, j+1)
  // of every interior cell, one new block per row above and below
  EXPECT_EQ(ilu1.blocks(), J.col.size() + 2 * std::size_t(9 - 1) * (6 - 1));
  EXPECT_GT(ilu2.blocks(), ilu1.blocks());
  // more fill, better approximation of the inverse
  double r[3];
  int l = 0;
  for (BlockIlu *p : {&ilu0, &ilu1, &ilu2}) {
    p->factor(J, V, 0.5);
    r[l++] = residual_of_solve(*p, J, V, 0.5);
  }
  EXPECT_GT(r[0], r[1]);
  EXPECT_GT(r[1], r[2]);
  EXPECT_GT(r[2], 1e-8); // still incomplete
}

TEST(BlockIlu, BadInputIsNamed) {
  BlockCsr J = grid_matrix(4, 3, 4, 3);
  const std::vector<double> V(J.rows(), 1.0);
  BlockIlu ilu;
  EXPECT_THROW(ilu.analyse(J, -1, {}), std::runtime_error);
  EXPECT_THROW(ilu.analyse(J, 1, std::vector<int>(J.rows(), 0)), std::runtime_error); // not a permutation
  ilu.analyse(J, 1, {});
  for (int k = J.row[5]; k < J.row[6]; ++k) // row 5 all zero: a zero pivot without a shift
    for (int e = 0; e < 16; ++e) J.val[std::size_t(k) * 16 + e] = 0.0;
  try {
    ilu.factor(J, V, 0.0);
    FAIL() << "a singular pivot was not reported";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("row 5"), std::string::npos) << e.what();
  }
}

// Several right-hand sides at once (every mode of a frequency) give exactly
// what each gives alone, in every storage, 2D and 3D block sizes.
TEST(BlockIlu, ManyRightHandSidesEqualOneAtATime) {
  for (int nv : {4, 5})
    for (IluStorage single : {IluStorage::Double, IluStorage::Single, IluStorage::Half}) {
      const BlockCsr J = grid_matrix(8, 5, nv, 4);
      const std::vector<double> V(J.rows(), 0.7);
      BlockIlu ilu;
      ilu.analyse(J, 2, {}, single);
      ilu.factor(J, V, 1.3);
      const std::size_t n = J.rows() * nv;
      std::vector<std::vector<cplx>> b(3, std::vector<cplx>(n)), x(3, std::vector<cplx>(n)), x1(3, std::vector<cplx>(n));
      for (int r = 0; r < 3; ++r)
        for (std::size_t i = 0; i < n; ++i) b[r][i] = cplx(std::sin(0.7 * i + r), std::cos(0.3 * i * (r + 1)));
      const cplx *bp[3] = {b[0].data(), b[1].data(), b[2].data()};
      cplx *xp[3] = {x[0].data(), x[1].data(), x[2].data()};
      ilu.solve(bp, xp, 3);
      for (int r = 0; r < 3; ++r) {
        ilu.solve(b[r].data(), x1[r].data());
        for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(x[r][i], x1[r][i]) << "nv " << nv << " rhs " << r << " entry " << i;
      }
      EXPECT_LT(residual_of_solve(ilu, J, V, 1.3), 0.5); // a preconditioner, not garbage
    }
}

// Factoring a matrix given as another one's blocks lumped by a map (the
// exact Jacobian onto the compact stencil) is factoring the lumped matrix.
TEST(BlockIlu, LumpedFactorIsTheFactorOfTheLumpedMatrix) {
  const BlockCsr A = grid_matrix(6, 5, 4, 3);
  const std::vector<double> V(A.rows(), 0.4);
  std::vector<int> lump(A.col.size());
  for (std::size_t r = 0; r < A.rows(); ++r)
    for (int k = A.row[r]; k < A.row[r + 1]; ++k) // the east coupling onto the diagonal, the rest kept
      lump[k] = A.col[k] == int(r) + 1 ? A.find(int(r), int(r)) : k;
  const BlockCsr P = lump_blocks(A, lump, A);
  std::vector<int> rcm(A.rows());
  for (std::size_t i = 0; i < rcm.size(); ++i) rcm[i] = int(rcm.size() - 1 - i);
  for (auto storage : {IluStorage::Double, IluStorage::Single}) {
    BlockIlu direct, lumped;
    direct.analyse(P, 1, rcm, storage);
    lumped.analyse(P, 1, rcm, storage);
    direct.factor(P, V, 1.5);
    lumped.factor(A, lump, V, 1.5);
    const auto [d, s] = solve_difference(direct, lumped, A.rows() * 4, 0.2, 0.9);
    EXPECT_LT(d, 1e-14 * s) << ilu_storage_name(storage);
    EXPECT_GT(residual_of_solve(lumped, A, V, 1.5), 1e-6); // A itself is not what was factored
  }
  BlockIlu ilu;
  ilu.analyse(P, 1, {}, IluStorage::Double);
  std::vector<int> bad(lump);
  bad[3] = int(P.col.size());
  EXPECT_THROW(ilu.factor(A, bad, V, 1.0), std::runtime_error);
  EXPECT_THROW(ilu.factor(A, std::vector<int>(2, 0), V, 1.0), std::runtime_error);
}

// The relaxed modified ILU: with ω = 1 the fill dropped from a row goes to
// its diagonal block, so the factors keep the block-row sums, L U c = P c
// for c the same in every cell; ω = 0 (ILU) does not; with full fill nothing
// is dropped and any ω gives the exact LU.
TEST(BlockIlu, ModifiedIluKeepsTheBlockRowSums) {
  for (int nv : {4, 5}) {
  SCOPED_TRACE("block size " + std::to_string(nv));
  const BlockCsr J = grid_matrix(7, 6, nv, 5);
  const std::vector<double> V(J.rows(), 0.2);
  const double sigma = 0.8;
  const std::size_t n = J.rows() * nv;
  const cplx c[5] = {cplx(1.0, 0.2), cplx(-0.5, 0.1), cplx(0.3, -0.7), cplx(2.0, 0.0), cplx(-0.4, 0.6)};
  std::vector<cplx> Pc(n, 0.0), x(n);
  for (std::size_t r = 0; r < J.rows(); ++r)
    for (int m = 0; m < nv; ++m) {
      Pc[nv * r + m] = cplx(0.0, sigma * V[r]) * c[m];
      for (int k = J.row[r]; k < J.row[r + 1]; ++k)
        for (int q = 0; q < nv; ++q) Pc[nv * r + m] += J.entry(k, m, q) * c[q];
    }
  auto error = [&](int levels, double omega) {
    BlockIlu ilu;
    ilu.analyse(J, levels, {}, IluStorage::Double);
    ilu.set_relaxation(omega);
    ilu.factor(J, V, sigma);
    ilu.solve(Pc.data(), x.data());
    double e = 0.0;
    for (std::size_t i = 0; i < n; ++i) e = std::max(e, std::abs(x[i] - c[i % nv]));
    return e;
  };
  EXPECT_LT(error(0, 1.0), 1e-12);
  EXPECT_LT(error(1, 1.0), 1e-12);
  EXPECT_GT(error(0, 0.0), 1e-4);
  EXPECT_GT(error(0, 0.5), 1e-6); // relaxed: in between
  BlockIlu full;
  full.analyse(J, 1000, {}, IluStorage::Double);
  full.set_relaxation(1.0);
  full.factor(J, V, sigma);
  EXPECT_LT(residual_of_solve(full, J, V, sigma), 1e-12);
  }
}

namespace {

// The plain reference: block ILU(k) of P (J + iσV) Pᵀ by the textbook IKJ
// elimination on dense complex blocks of the whole matrix, its level-of-fill
// pattern from a dense level matrix; solves by forward and back substitution.
// Slow and obvious, in complex double throughout.
struct ReferenceIlu {
  int nv = 0, n = 0;
  std::vector<int> perm;                  // new → old
  std::vector<char> in;                   // n × n: block (i, j) in the factor pattern
  std::vector<Eigen::MatrixXcd> L, U;     // n × n blocks (new ordering)

  ReferenceIlu(const BlockCsr &J, const std::vector<double> &V, double sigma, int levels, std::vector<int> p)
      : nv(J.nv), n(int(J.rows())), perm(std::move(p)) {
    if (perm.empty())
      for (int i = 0; i < n; ++i) perm.push_back(i);
    std::vector<int> inv(n);
    for (int i = 0; i < n; ++i) inv[perm[i]] = i;
    const int none = 1 << 20;
    std::vector<int> lev(std::size_t(n) * n, none);
    std::vector<Eigen::MatrixXcd> A(std::size_t(n) * n, Eigen::MatrixXcd::Zero(nv, nv));
    for (int r = 0; r < n; ++r) {
      const int i = inv[r];
      lev[std::size_t(i) * n + i] = 0;
      A[std::size_t(i) * n + i] += cplx(0.0, sigma * V[r]) * Eigen::MatrixXcd::Identity(nv, nv);
      for (int k = J.row[r]; k < J.row[r + 1]; ++k) {
        const int j = inv[J.col[k]];
        lev[std::size_t(i) * n + j] = 0;
        for (int a = 0; a < nv; ++a)
          for (int b = 0; b < nv; ++b) A[std::size_t(i) * n + j](a, b) += J.entry(k, a, b);
      }
    }
    for (int i = 0; i < n; ++i) // symbolic: lev(i, j) = min over k of lev(i, k) + lev(k, j) + 1
      for (int k = 0; k < i; ++k) {
        if (lev[std::size_t(i) * n + k] > levels) continue;
        for (int j = k + 1; j < n; ++j)
          if (lev[std::size_t(k) * n + j] <= levels)
            lev[std::size_t(i) * n + j] =
                std::min(lev[std::size_t(i) * n + j], lev[std::size_t(i) * n + k] + lev[std::size_t(k) * n + j] + 1);
      }
    in.resize(std::size_t(n) * n);
    for (std::size_t e = 0; e < in.size(); ++e) in[e] = lev[e] <= levels;
    for (int i = 0; i < n; ++i) // numeric, IKJ
      for (int k = 0; k < i; ++k) {
        if (!in[std::size_t(i) * n + k]) continue;
        A[std::size_t(i) * n + k] = A[std::size_t(i) * n + k] * A[std::size_t(k) * n + k].inverse();
        for (int j = k + 1; j < n; ++j)
          if (in[std::size_t(k) * n + j] && in[std::size_t(i) * n + j])
            A[std::size_t(i) * n + j] -= A[std::size_t(i) * n + k] * A[std::size_t(k) * n + j];
      }
    L = U = A;
  }

  std::vector<cplx> solve(const std::vector<cplx> &b) const {
    std::vector<Eigen::VectorXcd> y(n);
    for (int i = 0; i < n; ++i) {
      y[i] = Eigen::Map<const Eigen::VectorXcd>(b.data() + std::size_t(nv) * perm[i], nv);
      for (int k = 0; k < i; ++k)
        if (in[std::size_t(i) * n + k]) y[i] -= L[std::size_t(i) * n + k] * y[k];
    }
    for (int i = n - 1; i >= 0; --i) {
      for (int j = i + 1; j < n; ++j)
        if (in[std::size_t(i) * n + j]) y[i] -= U[std::size_t(i) * n + j] * y[j];
      y[i] = U[std::size_t(i) * n + i].inverse() * y[i];
    }
    std::vector<cplx> x(b.size());
    for (int i = 0; i < n; ++i)
      for (int m = 0; m < nv; ++m) x[std::size_t(nv) * perm[i] + m] = y[i](m);
    return x;
  }
};

double max_rel_diff(const std::vector<cplx> &a, const std::vector<cplx> &b) {
  double d = 0.0, s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i])), s = std::max(s, std::abs(b[i]));
  return d / s;
}

} // namespace

// The vector kernels (factorization and solves, 4×4 and 5×5, double, float
// and bfloat16 factors, one and several right-hand sides) against the plain
// reference, ILU(0) to ILU(2), natural and shuffled order. Double factors
// agree to round-off; float and bfloat16 factors to their rounding (6e-8
// and 4e-3 relative per entry, grown by the solve's few dozen operations
// per unknown) and not better, so the storage really is what it says.
TEST(BlockIlu, KernelsMatchAPlainReference) {
  for (int nv : {4, 5})
    for (int levels : {0, 1, 2}) {
      const BlockCsr J = grid_matrix(6, 5, nv, 20 + nv + levels);
      std::vector<double> V(J.rows());
      for (std::size_t r = 0; r < V.size(); ++r) V[r] = 0.5 + 0.1 * std::sin(double(r));
      std::vector<int> shuffled(J.rows());
      for (std::size_t i = 0; i < shuffled.size(); ++i) shuffled[i] = int((i * 7) % shuffled.size()); // 7 ⟂ 30
      for (const auto &perm : {std::vector<int>{}, shuffled}) {
        const ReferenceIlu ref(J, V, 1.7, levels, perm);
        const std::size_t n = J.rows() * nv;
        std::vector<std::vector<cplx>> b(3, std::vector<cplx>(n)), xref(3);
        for (int r = 0; r < 3; ++r) {
          for (std::size_t i = 0; i < n; ++i) b[r][i] = cplx(std::sin(0.7 * i + r), std::cos(0.3 * i * (r + 1)));
          xref[r] = ref.solve(b[r]);
        }
        for (IluStorage st : {IluStorage::Double, IluStorage::Single, IluStorage::Half}) {
          BlockIlu ilu;
          ilu.analyse(J, levels, perm, st);
          ilu.factor(J, V, 1.7);
          std::vector<std::vector<cplx>> x(3, std::vector<cplx>(n));
          const cplx *bp[3] = {b[0].data(), b[1].data(), b[2].data()};
          cplx *xp[3] = {x[0].data(), x[1].data(), x[2].data()};
          ilu.solve(bp, xp, 3);
          double worst = 0.0;
          for (int r = 0; r < 3; ++r) worst = std::max(worst, max_rel_diff(x[r], xref[r]));
          const double lo = st == IluStorage::Double ? 0.0 : st == IluStorage::Single ? 1e-9 : 1e-5;
          const double hi = st == IluStorage::Double ? 1e-13 : st == IluStorage::Single ? 3e-6 : 2e-2;
          EXPECT_LT(worst, hi) << "nv " << nv << " ILU(" << levels << ") " << ilu_storage_name(st)
                               << (perm.empty() ? " natural" : " shuffled");
          EXPECT_GE(worst, lo) << "nv " << nv << " " << ilu_storage_name(st);
          if (levels == 1 && !perm.empty())
            std::printf("  nv %d ILU(1) %-6s: max |x - x_ref| / max |x_ref| = %.2e\n", nv, ilu_storage_name(st), worst);
        }
      }
    }
}

// The operator product y = (J + iσV) x (jacobian/block_product.hpp) for 1 to
// 6 stacked vectors (the kernels take four at a time, then the rest), 4×4,
// 5×5 and another block size, against the plain complex sum.
TEST(BlockProduct, MatchesThePlainSum) {
  for (int nv : {3, 4, 5})
    for (int m = 1; m <= 6; ++m) {
      const BlockCsr J = grid_matrix(5, 4, nv, 40 + nv);
      std::vector<double> V(J.rows());
      for (std::size_t r = 0; r < V.size(); ++r) V[r] = 0.3 + 0.05 * double(r % 7);
      const double sigma = 0.9;
      const std::size_t n = J.rows() * nv;
      std::vector<cplx> x(m * n), y(m * n, cplx(7.0, 7.0));
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = cplx(std::sin(1.3 * i), std::cos(0.4 * i));
      shifted_product(J, V.data(), sigma, reinterpret_cast<const double *>(x.data()), reinterpret_cast<double *>(y.data()),
                      m, 2 * n);
      double err = 0.0, scale = 0.0;
      for (int v = 0; v < m; ++v)
        for (std::size_t r = 0; r < J.rows(); ++r)
          for (int a = 0; a < nv; ++a) {
            cplx ref = cplx(0.0, sigma * V[r]) * x[v * n + nv * r + a];
            for (int k = J.row[r]; k < J.row[r + 1]; ++k)
              for (int c = 0; c < nv; ++c) ref += J.entry(k, a, c) * x[v * n + nv * J.col[k] + c];
            err = std::max(err, std::abs(y[v * n + nv * r + a] - ref));
            scale = std::max(scale, std::abs(ref));
          }
      EXPECT_LT(err, 1e-14 * scale) << "nv " << nv << ", " << m << " vectors";
    }
}

// The single-precision operator (-lfd_operator_precision single): the product
// with J's values as float is the exact product of the float-rounded matrix
// (other than 5×5 blocks, sums in double: to 1e-14; 5×5 blocks, sums in
// float: within the float dot product's bound), and within float rounding of
// J's own (below 2^-24 relative per entry, so at most that times Σ|J||x| per
// row; 5×5: plus the sums' bound), but not equal to it (the rounding is
// really there).
TEST(BlockProduct, FloatValuesAreTheRoundedMatrixsProduct) {
  const double u = 1.0 / (1 << 24); // float's unit roundoff
  for (int nv : {3, 4, 5})
    for (int m : {1, 2, 5}) {
      const BlockCsr J = grid_matrix(5, 4, nv, 50 + nv);
      BlockCsr Jf = J; // J rounded to float, held in double
      const FloatBlocks f = float_blocks(J);
      for (std::size_t k = 0; k < J.col.size(); ++k) // float_blocks' layout back to J's
        for (int c = 0; c < nv; ++c)
          for (int a = 0; a < nv; ++a) {
            const std::size_t e = std::size_t(k) * nv * nv;
            const float v = nv == 5 ? f.val[e + (a < 4 ? 4 * c + a : 20 + c)] : f.val[e + c * nv + a];
            Jf.val[e + c * nv + a] = double(v);
            ASSERT_EQ(double(v), double(float(J.val[e + c * nv + a]))) << "float_blocks: entry (" << a << ", " << c << ")";
          }
      std::vector<double> V(J.rows());
      for (std::size_t r = 0; r < V.size(); ++r) V[r] = 0.3 + 0.05 * double(r % 7);
      const std::size_t n = J.rows() * nv;
      std::vector<cplx> x(m * n), y(m * n), yf(m * n), yd(m * n);
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = cplx(std::sin(1.3 * i), std::cos(0.4 * i));
      const double *xd = reinterpret_cast<const double *>(x.data());
      shifted_product(J, f, V.data(), 0.9, xd, reinterpret_cast<double *>(y.data()), m, 2 * n, 0.2);
      shifted_product(Jf, V.data(), 0.9, xd, reinterpret_cast<double *>(yf.data()), m, 2 * n, 0.2);
      shifted_product(J, V.data(), 0.9, xd, reinterpret_cast<double *>(yd.data()), m, 2 * n, 0.2);
      // 4×4 and other blocks sum in double: the rounded matrix's product to 1e-14. 5×5 blocks sum in
      // float: within the float dot product's bound, (terms + 2) u Σ|J||x| (x rounded too), of both.
      double to_rounded = 0.0, to_exact = 0.0, scale = 0.0, rounded_ratio = 0.0, exact_ratio = 0.0;
      for (int v = 0; v < m; ++v)
        for (std::size_t r = 0; r < J.rows(); ++r)
          for (int a = 0; a < nv; ++a) {
            const std::size_t i = v * n + nv * r + a;
            double row_abs = 0.0; // Σ_c |J_ac| |x_c| of the row
            for (int k = J.row[r]; k < J.row[r + 1]; ++k)
              for (int c = 0; c < nv; ++c) row_abs += std::abs(J.entry(k, a, c)) * std::abs(x[v * n + nv * J.col[k] + c]);
            const double terms = double(nv) * (J.row[r + 1] - J.row[r]);
            to_rounded = std::max(to_rounded, std::abs(y[i] - yf[i]));
            to_exact = std::max(to_exact, std::abs(y[i] - yd[i]) / row_abs);
            rounded_ratio = std::max(rounded_ratio, std::abs(y[i] - yf[i]) / ((terms + 2) * u * row_abs));
            exact_ratio = std::max(exact_ratio, std::abs(y[i] - yd[i]) / ((terms + 3) * u * row_abs));
            scale = std::max(scale, std::abs(yd[i]));
          }
      if (nv == 5) {
        EXPECT_LT(rounded_ratio, 1.0) << m << " vectors: float sums beyond the float dot product's bound";
        EXPECT_LT(exact_ratio, 1.0) << m << " vectors";
      } else {
        EXPECT_LT(to_rounded, 1e-14 * scale) << "nv " << nv << ", " << m << " vectors";
        EXPECT_LT(to_exact, u) << "nv " << nv << ", " << m << " vectors";
      }
      EXPECT_GT(to_exact, 1e-12) << "nv " << nv << ": float storage left J unrounded";
    }
}

// J as float plus the bfloat16 residue of its rounding (what the operator
// keeps once J in double is let go): hi + lo is J to 2⁻³² relative per entry
// (and not to float's 2⁻²⁴ alone: the residue is really there);
// restore_double gives those values back; split_product is the product of
// hi + lo in double, the double product's to 2⁻³² Σ|J||x| per row.
TEST(BlockProduct, FloatPlusResidueIsJToTwoToTheMinus32) {
  const double u32 = std::ldexp(1.0, -32);
  for (int nv : {3, 4, 5})
    for (int m : {1, 3}) {
      BlockCsr J = grid_matrix(6, 5, nv, 70 + nv);
      for (std::size_t e = 0; e < J.val.size(); ++e) J.val[e] *= std::exp(0.37 * double(e % 11) - 2.0); // magnitudes spread
      const FloatBlocks f = float_blocks(J, true);
      ASSERT_EQ(f.lo.size(), f.val.size());
      BlockCsr R = J;
      R.val.assign(J.val.size(), -1.0);
      restore_double(f, R);
      double worst = 0.0, worst_hi = 0.0;
      for (std::size_t k = 0; k < J.col.size(); ++k)
        for (int c = 0; c < nv; ++c)
          for (int a = 0; a < nv; ++a) {
            const std::size_t e = k * nv * nv + std::size_t(c) * nv + a, s = k * nv * nv + float_slot(nv, a, c);
            const double v = J.val[e];
            worst = std::max(worst, std::abs(double(f.val[s]) + double(f.lo[s]) - v) / std::abs(v));
            worst_hi = std::max(worst_hi, std::abs(double(f.val[s]) - v) / std::abs(v));
            ASSERT_EQ(R.val[e], double(f.val[s]) + double(f.lo[s])) << "restore_double, entry " << e;
          }
      EXPECT_LT(worst, u32) << "nv " << nv;
      EXPECT_GT(worst_hi, 64 * u32) << "nv " << nv << ": the float rounding is the larger error";
      std::vector<double> V(J.rows());
      for (std::size_t r = 0; r < V.size(); ++r) V[r] = 0.3 + 0.05 * double(r % 7);
      const std::size_t n = J.rows() * nv;
      std::vector<cplx> x(m * n), ys(m * n), yd(m * n);
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = cplx(std::sin(1.1 * i), std::cos(0.7 * i));
      const double *xd = reinterpret_cast<const double *>(x.data());
      BlockCsr P = J; // the pattern alone: split_product must not read J's values
      P.val.clear();
      split_product(P, f, V.data(), 0.9, xd, reinterpret_cast<double *>(ys.data()), m, 2 * n, 0.2);
      shifted_product(J, V.data(), 0.9, xd, reinterpret_cast<double *>(yd.data()), m, 2 * n, 0.2);
      double ratio = 0.0;
      for (int v = 0; v < m; ++v)
        for (std::size_t r = 0; r < J.rows(); ++r)
          for (int a = 0; a < nv; ++a) {
            double row_abs = 0.0;
            for (int k = J.row[r]; k < J.row[r + 1]; ++k)
              for (int c = 0; c < nv; ++c) row_abs += std::abs(J.entry(k, a, c)) * std::abs(x[v * n + nv * J.col[k] + c]);
            const std::size_t i = v * n + nv * r + a;
            ratio = std::max(ratio, std::abs(ys[i] - yd[i]) / ((u32 + 1e-14) * row_abs)); // + both sums' rounding
          }
      EXPECT_LT(ratio, 1.0) << "nv " << nv << ", " << m << " vectors";
    }
  BlockCsr J = grid_matrix(3, 3, 5, 1);
  FloatBlocks f = float_blocks(J); // no residue
  EXPECT_THROW(restore_double(f, J), std::runtime_error);
}

// split_product in chunks of rows (here many: 30 × 20 cells, ~2900 blocks
// against chunks of 320) on the rows of a rank's part: columns past the rows
// (ghost cells, as on an MPI rank), m stacked vectors `stride` apart with x
// and y over the local cells; bit for bit the double product of hi + lo
// (restore_double's J): the same kernel on the same rows.
TEST(BlockProduct, SplitProductInChunksWithGhostColumns) {
  for (int nv : {4, 5}) {
    BlockCsr J = grid_matrix(30, 20, nv, 7);
    const std::size_t rows = J.rows(), ghosts = 40, local = rows + ghosts;
    BlockCsr G; // every 7th row couples to a ghost cell, appended (columns ascending)
    G.nv = nv;
    G.row.push_back(0);
    for (std::size_t r = 0; r < rows; ++r) {
      for (int k = J.row[r]; k < J.row[r + 1]; ++k) {
        G.col.push_back(J.col[k]);
        G.val.insert(G.val.end(), J.block(k), J.block(k) + nv * nv);
      }
      if (r % 7 == 3) {
        G.col.push_back(int(rows + r % ghosts));
        for (int e = 0; e < nv * nv; ++e) G.val.push_back(0.1 * std::cos(double(e + r)));
      }
      G.row.push_back(int(G.col.size()));
    }
    const FloatBlocks f = float_blocks(G, true);
    BlockCsr R = G; // J as hi + lo in double: split_product's operator exactly
    restore_double(f, R);
    std::vector<double> V(rows);
    for (std::size_t r = 0; r < rows; ++r) V[r] = 0.5 + 0.01 * double(r % 13);
    const int m = 3;
    const std::size_t n = local * nv, stride = 2 * n;
    std::vector<cplx> x(m * n), ys(m * n, cplx(7.0, 7.0)), yd(m * n, cplx(7.0, 7.0));
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = cplx(std::sin(0.9 * i), std::cos(0.2 * i));
    const double *xd = reinterpret_cast<const double *>(x.data());
    BlockCsr P = G;
    P.val.clear();
    split_product(P, f, V.data(), 1.3, xd, reinterpret_cast<double *>(ys.data()), m, stride, 0.1);
    shifted_product(R, V.data(), 1.3, xd, reinterpret_cast<double *>(yd.data()), m, stride, 0.1);
    double d = 0.0, scale = 0.0;
    for (int v = 0; v < m; ++v)
      for (std::size_t i = 0; i < local * nv; ++i) {
        const std::size_t e = v * n + i;
        if (i >= rows * nv) { // the ghost rows of y are not written
          ASSERT_EQ(ys[e], cplx(7.0, 7.0)) << "nv " << nv << ": y written past the rows";
          continue;
        }
        d = std::max(d, std::abs(ys[e] - yd[e])), scale = std::max(scale, std::abs(yd[e]));
      }
    EXPECT_EQ(d, 0.0) << "nv " << nv << " (of " << scale << "): the same kernel on the same rows and values";
  }
}

// The factors from J's float values (with their residue, J's own values
// not read) are those from J in double: bit for bit when the rows sum in
// float (5×5 blocks stored in float or bfloat16, whose rows read J rounded
// to float either way), within the residue's 2⁻³² otherwise; lumped or not.
TEST(BlockIlu, FactorsFromFloatValuesAreThoseOfJ) {
  for (int nv : {4, 5})
    for (IluStorage storage : {IluStorage::Double, IluStorage::Single, IluStorage::Half})
      for (bool lumped : {false, true}) {
        const BlockCsr A = grid_matrix(7, 5, nv, 90 + nv);
        std::vector<int> lump(A.col.size());
        for (std::size_t r = 0; r < A.rows(); ++r)
          for (int k = A.row[r]; k < A.row[r + 1]; ++k) lump[k] = A.col[k] == int(r) + 1 ? A.find(int(r), int(r)) : k;
        const BlockCsr P = lumped ? lump_blocks(A, lump, A) : A;
        const std::vector<double> V(A.rows(), 0.6);
        const FloatBlocks f = float_blocks(A, true);
        BlockCsr pattern = A;
        pattern.val.clear();
        BlockIlu from_j, from_f;
        from_j.analyse(P, 2, {}, storage);
        from_f.analyse(P, 2, {}, storage);
        if (lumped) from_j.factor(A, lump, V, 1.1, 0.05);
        else from_j.factor(A, V, 1.1, 0.05);
        from_f.factor(pattern, f.val.data(), f.lo.data(), lumped ? &lump : nullptr, V, 1.1, 0.05);
        const auto [d, s] = solve_difference(from_j, from_f, A.rows() * nv, 0.3, 0.8);
        // rows summed in double: the residue's 2⁻³² moves the factors before
        // their rounding to the storage, which it can flip by a unit of it
        const double unit = storage == IluStorage::Double ? 1e-8 / 16 : storage == IluStorage::Single ? std::ldexp(1.0, -24) : std::ldexp(1.0, -8);
        if (nv == 5 && storage != IluStorage::Double) EXPECT_EQ(d, 0.0) << ilu_storage_name(storage);
        else EXPECT_LT(d, 16 * unit * s) << "nv " << nv << " " << ilu_storage_name(storage) << (lumped ? " lumped" : "");
      }
  const BlockCsr A = grid_matrix(3, 3, 5, 2);
  BlockIlu ilu;
  ilu.analyse(A, 0, {});
  EXPECT_THROW(ilu.factor(A, nullptr, nullptr, nullptr, std::vector<double>(A.rows(), 1.0), 1.0), std::runtime_error);
}

// Block dropping of small fill (-lfd_ilu_drop): a tolerance below every
// fill block keeps ILU(k) exactly; one above all of them leaves the ILU(0)
// pattern and factors (an ILU(k) with all its fill dropped as it arises is
// ILU(0), the same updates in the same order); one in between keeps some
// fill, with a residual between the two. A second factor() on the same
// analysed pattern, after the first compacted its storage, is a fresh one.
TEST(BlockIlu, DroppingSmallFill) {
  for (int nv : {4, 5})
    for (IluStorage st : {IluStorage::Double, IluStorage::Half}) {
      SCOPED_TRACE("block size " + std::to_string(nv) + ", storage " + ilu_storage_name(st));
      const BlockCsr J = grid_matrix(9, 7, nv, 5);
      const std::vector<double> V(J.rows(), 0.6);
      BlockIlu ilu0, ilu2, keep, none, some;
      ilu0.analyse(J, 0, {}, st);
      ilu0.factor(J, V, 0.8);
      ilu2.analyse(J, 2, {}, st);
      ilu2.factor(J, V, 0.8);
      for (BlockIlu *p : {&keep, &none, &some}) p->analyse(J, 2, {}, st);
      keep.set_drop_tolerance(1e-300);
      none.set_drop_tolerance(1e3);
      some.set_drop_tolerance(0.04);
      for (BlockIlu *p : {&keep, &none, &some}) p->factor(J, V, 0.8);
      const std::size_t n = J.rows() * nv;
      std::vector<cplx> b(n), x(n), y(n);
      for (std::size_t i = 0; i < n; ++i) b[i] = cplx(std::sin(0.9 * i), std::cos(0.4 * i));
      const auto same = [&](const BlockIlu &a, const BlockIlu &c) {
        a.solve(b.data(), x.data());
        c.solve(b.data(), y.data());
        return max_rel_diff(x, y);
      };
      EXPECT_EQ(keep.blocks(), ilu2.blocks());
      EXPECT_EQ(same(keep, ilu2), 0.0);
      EXPECT_EQ(none.blocks(), ilu0.blocks());
      EXPECT_EQ(none.pattern_blocks(), ilu2.blocks());
      EXPECT_LT(none.bytes(), ilu2.bytes());
      EXPECT_LT(same(none, ilu0), st == IluStorage::Double ? 1e-13 : 1e-6);
      EXPECT_GT(some.blocks(), ilu0.blocks());
      EXPECT_LT(some.blocks(), ilu2.blocks());
      const double r0 = residual_of_solve(ilu0, J, V, 0.8), r2 = residual_of_solve(ilu2, J, V, 0.8),
                   rs = residual_of_solve(some, J, V, 0.8);
      EXPECT_LT(rs, r0);
      EXPECT_GT(rs, r2);
      // refactored at another shift on the compacted storage = analysed and factored afresh
      BlockIlu fresh;
      fresh.analyse(J, 2, {}, st);
      fresh.set_drop_tolerance(0.04);
      fresh.factor(J, V, 1.7);
      some.factor(J, V, 1.7);
      EXPECT_EQ(some.blocks(), fresh.blocks());
      EXPECT_EQ(same(some, fresh), 0.0);
    }
}

// Real factors (σ = 0, the factors of J + ρV): 5×5 bfloat16 blocks are
// factored in real arithmetic (factor_rows_real5), stored real, 25 values
// each, and solved by their own kernel (row5_real) on the real and
// imaginary parts at once. The complex factorization of the same matrix
// (σ = 1e-300, which the float work row rounds to an imaginary part of
// zero), stored and solved complex, gives the same solution to float
// round-off (1.3-1.8e-7; a factor value rounded the other way to bfloat16
// would move it by ~1e-3), with ILU(0) to ILU(2), dropping, a shuffled
// order and one and three right-hand sides, and the real factors take half
// the bytes; a refactorization at σ > 0 on the same storage is complex again
// and equals a fresh one. A wrong place of one value in the real layout
// moves the solution by percents.
TEST(BlockIlu, RealFactorsMatchTheComplexKernels) {
  const BlockCsr J = grid_matrix(9, 7, 5, 11);
  std::vector<double> V(J.rows());
  for (std::size_t r = 0; r < V.size(); ++r) V[r] = 0.4 + 0.2 * std::cos(double(r));
  std::vector<int> shuffled(J.rows());
  for (std::size_t i = 0; i < shuffled.size(); ++i) shuffled[i] = int((i * 8) % shuffled.size()); // 8 ⟂ 63
  const std::size_t n = J.rows() * 5;
  for (int levels : {0, 1, 2})
    for (double drop : {0.0, 0.04})
      for (const auto &perm : {std::vector<int>{}, shuffled}) {
        SCOPED_TRACE("ILU(" + std::to_string(levels) + ") drop " + std::to_string(drop) +
                     (perm.empty() ? " natural" : " shuffled"));
        BlockIlu real, cplxf;
        for (BlockIlu *p : {&real, &cplxf}) p->analyse(J, levels, perm, IluStorage::Half), p->set_drop_tolerance(drop);
        real.factor(J, V, 0.0, 1.3);
        cplxf.factor(J, V, 1e-300, 1.3);
        double worst = 0.0;
        ASSERT_TRUE(real.real_factors());
        ASSERT_FALSE(cplxf.real_factors());
        EXPECT_EQ(real.blocks(), cplxf.blocks());
        EXPECT_EQ(2 * (real.bytes() - (real.blocks() + 2 * real.rows() + 1) * sizeof(int)),
                  cplxf.bytes() - (cplxf.blocks() + 2 * cplxf.rows() + 1) * sizeof(int));
        std::vector<std::vector<cplx>> b(3, std::vector<cplx>(n)), x(3, std::vector<cplx>(n)), y(3, std::vector<cplx>(n));
        for (int r = 0; r < 3; ++r)
          for (std::size_t i = 0; i < n; ++i) b[r][i] = cplx(std::sin(0.7 * i + r), std::cos(0.3 * i * (r + 1)));
        const cplx *bp[3] = {b[0].data(), b[1].data(), b[2].data()};
        cplx *xp[3] = {x[0].data(), x[1].data(), x[2].data()}, *yp[3] = {y[0].data(), y[1].data(), y[2].data()};
        for (int m : {1, 3}) {
          real.solve(bp, xp, m);
          cplxf.solve(bp, yp, m);
          for (int r = 0; r < m; ++r) {
            worst = std::max(worst, max_rel_diff(x[r], y[r]));
            EXPECT_LT(max_rel_diff(x[r], y[r]), 1e-5) << m << " right-hand sides, #" << r;
            EXPECT_GT(max_rel_diff(x[r], b[r]), 1e-2); // a solve, not a copy
          }
        }
        std::printf("  ILU(%d) drop %.2f %s: real against complex factors %.2e\n", levels, drop,
                    perm.empty() ? "natural " : "shuffled", worst);
        real.factor(J, V, 0.9, 0.0); // complex again on the same storage
        EXPECT_FALSE(real.real_factors());
        BlockIlu fresh;
        fresh.analyse(J, levels, perm, IluStorage::Half);
        fresh.set_drop_tolerance(drop);
        fresh.factor(J, V, 0.9, 0.0);
        fresh.solve(bp, xp, 1);
        real.solve(bp, yp, 1);
        EXPECT_EQ(max_rel_diff(x[0], y[0]), 0.0);
      }
}
