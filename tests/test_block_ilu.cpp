// The block ILU(k) of the frequency-domain preconditioner (precond/block_ilu):
// with fill enough for the whole profile it is the exact LU (solves to
// round-off in double storage, to single-precision round-off in float);
// ILU(0) keeps the matrix pattern, ILU(k) adds the level-k fill of a 5-point
// grid; any ordering gives the same exact LU; bad input names the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

} // namespace

TEST(BlockIlu, FullFillIsTheExactLuInAnyOrdering) {
  const BlockCsr J = grid_matrix(7, 5, 4, 1);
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
    const std::size_t n = A.rows() * 4;
    std::vector<cplx> b(n), x1(n), x2(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = cplx(std::cos(0.2 * i), std::sin(0.9 * i));
    direct.solve(b.data(), x1.data());
    lumped.solve(b.data(), x2.data());
    double d = 0, s = 0;
    for (std::size_t i = 0; i < n; ++i) d = std::max(d, std::abs(x1[i] - x2[i])), s = std::max(s, std::abs(x1[i]));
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
  const BlockCsr J = grid_matrix(7, 6, 4, 5);
  const std::vector<double> V(J.rows(), 0.2);
  const double sigma = 0.8;
  const std::size_t n = J.rows() * 4;
  const cplx c[4] = {cplx(1.0, 0.2), cplx(-0.5, 0.1), cplx(0.3, -0.7), cplx(2.0, 0.0)};
  std::vector<cplx> Pc(n, 0.0), x(n);
  for (std::size_t r = 0; r < J.rows(); ++r)
    for (int m = 0; m < 4; ++m) {
      Pc[4 * r + m] = cplx(0.0, sigma * V[r]) * c[m];
      for (int k = J.row[r]; k < J.row[r + 1]; ++k)
        for (int q = 0; q < 4; ++q) Pc[4 * r + m] += J.entry(k, m, q) * c[q];
    }
  auto error = [&](int levels, double omega) {
    BlockIlu ilu;
    ilu.analyse(J, levels, {}, IluStorage::Double);
    ilu.set_relaxation(omega);
    ilu.factor(J, V, sigma);
    ilu.solve(Pc.data(), x.data());
    double e = 0.0;
    for (std::size_t i = 0; i < n; ++i) e = std::max(e, std::abs(x[i] - c[i % 4]));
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
