#include "solvers/grid_sequencing.hpp"

#include <map>
#include <tuple>

namespace sdeu {

namespace {

bool halves(int n) { return n % 2 == 0 && n >= 2; }
int coarse_k(const Block &b) { return b.nk > 1 ? b.nk / 2 : b.nk; }

} // namespace

bool coarsenable(const Grid &g, std::size_t min_cells) {
  std::size_t cells = 0;
  for (const Block &b : g.blocks) {
    if (!halves(b.ni) || !halves(b.nj) || (b.nk > 1 && !halves(b.nk))) return false;
    cells += std::size_t(b.ni / 2) * (b.nj / 2) * std::max(1, coarse_k(b));
  }
  for (const BoundaryPatch &pt : g.patches)
    for (int d = 0; d < 2; ++d) {
      // a patch along a one-layer k keeps its k range
      const bool k_of_one_layer = (pt.side == BlockSide::IMin || pt.side == BlockSide::IMax || pt.side == BlockSide::JMin ||
                                   pt.side == BlockSide::JMax) && d == 1 && g.blocks[pt.block].nk <= 1;
      if (!k_of_one_layer && (pt.lo[d] % 2 || pt.hi[d] % 2)) return false;
    }
  return cells >= min_cells;
}

Grid coarsen(const Grid &g) {
  Grid c;
  c.dim = g.dim;
  for (const Block &b : g.blocks) {
    Block cb;
    cb.name = b.name;
    cb.resize(b.ni / 2, b.nj / 2, coarse_k(b));
    const int sk = b.nk > 1 ? 2 : 1;
    for (int k = 0; k < cb.nodes_k(); ++k)
      for (int j = 0; j < cb.nodes_j(); ++j)
        for (int i = 0; i < cb.nodes_i(); ++i) {
          const std::size_t from = b.node(2 * i, 2 * j, sk * k), to = cb.node(i, j, k);
          cb.x[to] = b.x[from];
          cb.y[to] = b.y[from];
          cb.z[to] = b.z[from];
        }
    c.blocks.push_back(std::move(cb));
  }
  for (BoundaryPatch pt : g.patches) {
    const bool along_k_second = pt.side != BlockSide::KMin && pt.side != BlockSide::KMax;
    for (int d = 0; d < 2; ++d) {
      if (d == 1 && along_k_second && g.blocks[pt.block].nk <= 1) continue;
      pt.lo[d] /= 2;
      pt.hi[d] /= 2;
    }
    c.patches.push_back(pt);
  }
  return c;
}

std::vector<long> coarse_cell_of(const Grid &fine, const Connectivity &fine_conn, const Connectivity &coarse_conn) {
  std::map<std::tuple<int, int, int, int>, long> index;
  for (std::size_t c = 0; c < coarse_conn.cells; ++c) {
    const CellIndex &ci = coarse_conn.cell_index[c];
    index[{ci.block, ci.i, ci.j, ci.k}] = long(c);
  }
  std::vector<long> from(fine_conn.cells);
  for (std::size_t c = 0; c < fine_conn.cells; ++c) {
    const CellIndex &ci = fine_conn.cell_index[c];
    const int k = fine.blocks[ci.block].nk > 1 ? ci.k / 2 : ci.k;
    from[c] = index.at({ci.block, ci.i / 2, ci.j / 2, k});
  }
  return from;
}

} // namespace sdeu
