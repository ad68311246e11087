// Cost of the block kernels per block row and per stored block, 4×4 (2D)
// against 5×5 (3D): the block ILU's factorization and triangular solves
// (float and bfloat16 factors, one and two right-hand sides) and the
// operator product y = (J + iσV) x (jacobian/block_product.hpp), on the
// same block pattern (the compact 5-point stencil of a 2D grid, ILU(2) in
// natural order, as the C-grid case files factor) so that only the block
// size differs, and for 5×5 also on the 7-point stencil of a 3D grid.
// Diagonally dominant blocks: the kernels' cost does not depend on
// the values. Prints microseconds per block row and nanoseconds per block.
//
//   ./build/bench/bench_core_blocks [ni nj nk]
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_util.hpp"
#include "jacobian/block_product.hpp"
#include "precond/block_ilu.hpp"

using namespace sdeu;

namespace {

// face-neighbour stencil of an ni × nj (× nk) grid of cells
BlockCsr stencil_matrix(int ni, int nj, int nk, int nv) {
  BlockCsr J;
  J.nv = nv;
  J.row.push_back(0);
  const int plane = ni * nj;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const int c = (k * nj + j) * ni + i;
        if (k > 0) J.col.push_back(c - plane);
        if (j > 0) J.col.push_back(c - ni);
        if (i > 0) J.col.push_back(c - 1);
        J.col.push_back(c);
        if (i < ni - 1) J.col.push_back(c + 1);
        if (j < nj - 1) J.col.push_back(c + ni);
        if (k < nk - 1) J.col.push_back(c + plane);
        J.row.push_back(int(J.col.size()));
      }
  J.val.resize(J.col.size() * nv * nv);
  for (std::size_t e = 0; e < J.val.size(); ++e) J.val[e] = std::sin(0.37 * double(e)); // any values will do
  for (std::size_t r = 0; r < J.rows(); ++r) // ... with a dominant diagonal, as V/Δt or iωV make it
    for (int m = 0; m < nv; ++m) J.val[(std::size_t(J.find(int(r), int(r))) * nv + m) * nv + m] += 8.0;
  return J;
}

void measure(const char *label, const BlockCsr &J) {
  const std::size_t rows = J.rows(), n = rows * J.nv;
  const std::vector<double> V(rows, 0.5);
  std::vector<std::complex<double>> b(2 * n), x(2 * n);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = {std::sin(0.3 * i), std::cos(0.7 * i)};
  const std::complex<double> *bp[2] = {b.data(), b.data() + n};
  std::complex<double> *xp[2] = {x.data(), x.data() + n};
  std::printf("%s: %zu block rows, %zu blocks of J (%.1f per row)\n", label, rows, J.col.size(),
              double(J.col.size()) / rows);
  for (IluStorage st : {IluStorage::Single, IluStorage::Half}) {
    BlockIlu ilu;
    ilu.analyse(J, 2, {}, st);
    const double tf = bench::best_of_three([&] { ilu.factor(J, V, 1.0); });
    const double t1 = bench::best_of_three([&] { ilu.solve(bp, xp, 1); });
    const double t2 = bench::best_of_three([&] { ilu.solve(bp, xp, 2); });
    const double nb = double(ilu.blocks());
    std::printf("  ILU(2) %-6s factors, %.1f blocks/row: factor %7.3f us/row (%5.1f ns/block)   solve 1 rhs %6.3f us/row "
                "(%4.2f ns/block)   2 rhs %6.3f us/row (%4.2f ns/block/rhs)\n",
                ilu_storage_name(st), nb / rows, 1e6 * tf / rows, 1e9 * tf / nb, 1e6 * t1 / rows, 1e9 * t1 / nb,
                1e6 * t2 / rows, 1e9 * t2 / nb / 2);
    if (st != IluStorage::Half || J.nv != 5) continue;
    // the real factors of J + V (sigma 0: BlockIlu::real_factors, -lfd_ilu_real_below)
    const double rf = bench::best_of_three([&] { ilu.factor(J, V, 0.0, 1.0); });
    const double r1 = bench::best_of_three([&] { ilu.solve(bp, xp, 1); });
    const double r2 = bench::best_of_three([&] { ilu.solve(bp, xp, 2); });
    std::printf("  ILU(2) half real factors, %.1f blocks/row: factor %7.3f us/row (%5.1f ns/block)   solve 1 rhs %6.3f us/row "
                "(%4.2f ns/block)   2 rhs %6.3f us/row (%4.2f ns/block/rhs)\n",
                nb / rows, 1e6 * rf / rows, 1e9 * rf / nb, 1e6 * r1 / rows, 1e9 * r1 / nb, 1e6 * r2 / rows, 1e9 * r2 / nb / 2);
  }
  std::vector<double> y(4 * n);
  const FloatBlocks Jf = float_blocks(J); // -lfd_operator_precision single
  for (bool single : {false, true})
    for (int m : {1, 2}) {
      const double *xd = reinterpret_cast<const double *>(b.data());
      const double t = bench::best_of_three([&] {
        if (single) shifted_product(J, Jf, V.data(), 0.7, xd, y.data(), m, 2 * n);
        else shifted_product(J, V.data(), 0.7, xd, y.data(), m, 2 * n);
      });
      std::printf("  product (J + i sigma V) x, %-6s J, %d vector%s: %6.3f us/row (%4.2f ns/block/vector)\n",
                  single ? "float" : "double", m, m > 1 ? "s" : " ", 1e6 * t / rows, 1e9 * t / J.col.size() / m);
    }
}

} // namespace

int main(int argc, char **argv) {
  const int ni = argc > 3 ? std::atoi(argv[1]) : 180, nj = argc > 3 ? std::atoi(argv[2]) : 30,
            nk = argc > 3 ? std::atoi(argv[3]) : 8;
  std::printf("machine: %s, 1 core\n", bench::cpu_model().c_str());
  measure("4x4 blocks, 2D 5-point stencil", stencil_matrix(ni, nj, 1, 4));
  measure("5x5 blocks, the same 2D stencil", stencil_matrix(ni, nj, 1, 5));
  measure("5x5 blocks, 3D 7-point stencil", stencil_matrix(ni, nj, nk, 5));
  return 0;
}
