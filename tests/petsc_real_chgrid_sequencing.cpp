// Grid sequencing (solvers/grid_sequencing) on the C-H wing grid: a LANN
// grid whose wake and wing cell counts are divisible by 4 coarsens twice, each
// coarse grid valid (check_grid: positive volumes, flat corners at the tip
// sheet's leading edge), its wall patch halved onto the same wing and its tip
// sheet and wake still matched as interior faces.
#include "lann_for_tests.hpp"
#include "mesh/connectivity.hpp"
#include "mesh/grid_quality.hpp"
#include "petsc_test_main.hpp"
#include "solvers/grid_sequencing.hpp"

using namespace sdeu;

TEST(CHGridSequencing, CoarseGridsValidWithHalvedPatches) {
  Grid g = make_ch_grid(test_grids::lann_wing(), test_grids::lann_options(96, 12, 16, 24, 12, 0.008, 0.02, 0.008));
  int ni = 96, ni_wake = 12, nj = 16, nk = 24, nk_wing = 12;
  for (int level = 1; level <= 2; ++level) {
    ASSERT_TRUE(coarsenable(g, 100)) << "level " << level;
    g = coarsen(g);
    ni /= 2, ni_wake /= 2, nj /= 2, nk /= 2, nk_wing /= 2;
    EXPECT_NO_THROW(check_grid(g)) << "level " << level;
    const Connectivity conn = build_connectivity(g);
    std::size_t wall = 0, sym = 0, far = 0;
    for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f) {
      const int kind = conn.faces[f].boundary;
      (kind == int(BoundaryKind::Wall) ? wall : kind == int(BoundaryKind::Symmetry) ? sym : far)++;
    }
    EXPECT_EQ(wall, std::size_t(ni - 2 * ni_wake) * nk_wing) << "level " << level;
    EXPECT_EQ(sym, std::size_t(ni) * nj) << "level " << level;
    // far field only on j-max, i-min, i-max and k-max: the cuts all matched
    EXPECT_EQ(far, std::size_t(ni) * nk + 2 * std::size_t(nj) * nk + std::size_t(ni) * nj) << "level " << level;
  }
  // a third level would put the wall patch on the odd node lines ni_wake = 3, nk_wing = 3
  EXPECT_FALSE(coarsenable(g, 1));
}
