// The cuts of mesh/partition.hpp on a coarse LANN C-H grid: every cell owned
// by one rank, the ranks balanced by count, the PETSc numbering a
// permutation with each rank's cells contiguous and in natural order, and
// the slabs lying where the cut says.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "lann_for_tests.hpp"
#include "mesh/chgrid.hpp"
#include "mesh/connectivity.hpp"
#include "mesh/partition.hpp"

namespace sdeu {
namespace {

const Connectivity &lann_conn() {
  // the agreement tests' coarse LANN grid (mpi_agreement_for_tests.hpp), 3200 cells
  static const Connectivity c = [] {
    CHGridOptions o = test_grids::lann_options(40, 8, 8, 10, 6, 0.01, 0.02, 0.02);
    o.root_spacing = 0.1;
    o.tip_spacing = 0.05;
    return build_connectivity(make_ch_grid(test_grids::lann_wing(), o));
  }();
  return c;
}

TEST(Partition, ParsesCutsAndRefusesOthers) {
  EXPECT_TRUE(parse_partition_cut("natural").natural());
  EXPECT_EQ(partition_cut_name(parse_partition_cut("j")), "j");
  EXPECT_EQ(partition_cut_name(parse_partition_cut("ji")), "ji");
  for (const char *bad : {"", "x", "jj", "ijk", "Natural"}) EXPECT_THROW(parse_partition_cut(bad), std::invalid_argument) << bad;
}

TEST(Partition, EveryCellOnceBalancedInNaturalOrderPerRank) {
  const Connectivity &g = lann_conn();
  for (const char *name : {"natural", "i", "j", "k", "ji", "jk"})
    for (int size : {1, 2, 3, 4, 8}) {
      const CellPartition p = partition_cells(g, size, parse_partition_cut(name));
      ASSERT_EQ(p.offset.size(), std::size_t(size) + 1);
      EXPECT_EQ(p.offset.front(), 0u);
      EXPECT_EQ(p.offset.back(), g.cells);
      std::size_t lo = g.cells, hi = 0;
      for (int r = 0; r < size; ++r) {
        const std::size_t n = p.offset[r + 1] - p.offset[r];
        lo = std::min(lo, n), hi = std::max(hi, n);
        for (std::size_t id = p.offset[r] + 1; id < p.offset[r + 1]; ++id)
          EXPECT_LT(p.natural(int(id) - 1), p.natural(int(id))) << name << " rank " << r << ": not in natural order";
      }
      EXPECT_LE(hi - lo, 1u) << name << " on " << size << " ranks";
      std::vector<int> seen(g.cells, 0);
      for (std::size_t id = 0; id < g.cells; ++id) {
        ++seen[std::size_t(p.natural(int(id)))];
        EXPECT_EQ(p.petsc(p.natural(int(id))), int(id));
      }
      EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), long(g.cells)) << name << " on " << size << " ranks";
    }
}

// the slabs: along j on 2 ranks rank 0 holds the inner half of the j rings;
// ji on 4 ranks: the inner half cut round the C (i) in two
TEST(Partition, SlabsLieAlongTheirIndex) {
  const Connectivity &g = lann_conn();
  int nj = 0, ni = 0;
  for (const CellIndex &c : g.cell_index) nj = std::max(nj, c.j + 1), ni = std::max(ni, c.i + 1);
  const CellPartition j2 = partition_cells(g, 2, parse_partition_cut("j"));
  for (std::size_t id = 0; id < g.cells; ++id) {
    const CellIndex &c = g.cell_index[std::size_t(j2.natural(int(id)))];
    EXPECT_EQ(id < j2.offset[1], c.j < nj / 2) << "cell " << j2.natural(int(id));
  }
  const CellPartition ji = partition_cells(g, 4, parse_partition_cut("ji"));
  for (int r = 0; r < 4; ++r)
    for (std::size_t id = ji.offset[r]; id < ji.offset[r + 1]; ++id) {
      const CellIndex &c = g.cell_index[std::size_t(ji.natural(int(id)))];
      EXPECT_EQ(c.j < nj / 2, r < 2);
      EXPECT_EQ(c.i < ni / 2, r % 2 == 0);
    }
}

TEST(Partition, LocalConnectivityHaloOfAJCut) {
  // the j cut of a C-H grid: two ghost layers of the cut's j rings, plus
  // nothing else (the C's wake cut and the sheet beyond the tip join j = 0 cells only)
  const Connectivity &g = lann_conn();
  int ni = 0, nk = 0;
  for (const CellIndex &c : g.cell_index) ni = std::max(ni, c.i + 1), nk = std::max(nk, c.k + 1);
  const CellPartition p = partition_cells(g, 2, parse_partition_cut("j"));
  for (int r = 0; r < 2; ++r) {
    LocalNumbering num;
    const Connectivity l = local_connectivity(g, p, r, &num);
    EXPECT_EQ(num.owned, g.cells / 2);
    EXPECT_EQ(num.ghosts(), std::size_t(2 * ni * nk));
    EXPECT_EQ(l.cells, num.cell_global.size());
    for (std::size_t c = 0; c < num.cell_global.size(); ++c) EXPECT_EQ(p.petsc(num.cell_global[c]), num.cell_petsc[c]);
    EXPECT_TRUE(std::is_sorted(num.cell_petsc.begin() + long(num.owned), num.cell_petsc.end()));
  }
}

} // namespace
} // namespace sdeu
