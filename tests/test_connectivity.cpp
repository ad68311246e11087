// Connectivity of generated grids: the C-grid wake cut and the H-grid block
// interface are found and the MUSCL stencils continue across them; discrete
// conservation holds across the cut; a mismatched interface is an error that
// names the block and the cell.
#include <gtest/gtest.h>

#include <random>

#include "grids_for_tests.hpp"
#include "mesh/grid_factory.hpp"
#include "physics/flow_conditions.hpp"

using namespace sdeu;

namespace {

std::size_t count_kind(const Connectivity &c, BoundaryKind k) {
  std::size_t n = 0;
  for (std::size_t f = c.interior_faces; f < c.faces.size(); ++f) n += c.faces[f].boundary == int(k);
  return n;
}

// C-grid of 60 x 12 cells, 10 wake cells on each side of the cut
Grid cgrid_60x12() {
  GridSpec s;
  s.ni = 60;
  s.ni_wake = 10;
  s.nj = 12;
  return make_grid(s);
}

} // namespace

TEST(Connectivity, CGridWakeCut) {
  const Grid g = cgrid_60x12();
  const Connectivity c = build_connectivity(g);
  // 40 wall faces on j = 0, the 2·10 wake faces of j = 0 pair into 10 interior faces
  EXPECT_EQ(count_kind(c, BoundaryKind::Wall), 40u);
  EXPECT_EQ(count_kind(c, BoundaryKind::FarField), 2u * 12 + 60);
  EXPECT_EQ(c.interior_faces, std::size_t(59 * 12 + 60 * 11 + 10));
  // a face across the cut: cells (i, 0) and (ni−1−i, 0); LL and RR are the j = 1 cells
  int across = 0;
  for (std::size_t f = 0; f < c.interior_faces; ++f) {
    const Face &face = c.faces[f];
    const CellIndex L = c.cell_index[face.cell[1]], R = c.cell_index[face.cell[2]];
    if (L.j == 0 && R.j == 0 && L.i + R.i == 59 && std::abs(L.i - R.i) > 1) {
      ++across;
      ASSERT_NE(face.cell[0], kNoCell);
      ASSERT_NE(face.cell[3], kNoCell);
      EXPECT_EQ(c.cell_index[face.cell[0]].i, L.i);
      EXPECT_EQ(c.cell_index[face.cell[0]].j, 1);
      EXPECT_EQ(c.cell_index[face.cell[3]].i, R.i);
      EXPECT_EQ(c.cell_index[face.cell[3]].j, 1);
    }
  }
  EXPECT_EQ(across, 10);
}

TEST(Connectivity, ConservationAcrossTheWakeCut) {
  const Grid g = cgrid_60x12();
  const Connectivity c = build_connectivity(g);
  const auto X = gather_coordinates(g);
  const auto geo = compute_geometry(c, X.data());
  FlowSpec f;
  f.mach = 0.7;
  const Scheme<2> sch = make_scheme<2>(f, c, X);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.9, 1.1);
  std::vector<double> q = uniform_state<2>(c, sch.q_inf), R(q.size());
  for (auto &x : q) x *= u(rng);
  residual<2>(c, sch, geo, q.data(), R.data());
  double total[4] = {0, 0, 0, 0}, bnd[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < c.cells; ++i)
    for (int m = 0; m < 4; ++m) total[m] += R[4 * i + m];
  for (std::size_t fi = c.interior_faces; fi < c.faces.size(); ++fi) {
    const auto F = face_flux<2>(sch, c.faces[fi], geo, fi, q.data(), circulation<2>(c, sch, geo, q.data()));
    for (int m = 0; m < 4; ++m) bnd[m] += F[m];
  }
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(total[m], bnd[m], 1e-12);
}

TEST(Connectivity, HGridInterface) {
  GridSpec s;
  s.airfoil = "parabolic:0.03";
  const Connectivity c = build_connectivity(make_grid(s));
  EXPECT_EQ(count_kind(c, BoundaryKind::Wall), 120u);
  EXPECT_EQ(c.interior_faces, std::size_t(2 * (119 * 30 + 120 * 29) + 60));
}

TEST(Connectivity, MismatchedInterfaceNamesBlockAndCell) {
  Grid g = test_grids::curved_box_two_blocks(8);
  // shift the interface nodes of block 1 by a third of a cell along the interface
  Block &b = g.blocks[1];
  const double dy = (b.y[b.node(0, 1)] - b.y[b.node(0, 0)]) / 3.0;
  for (int j = 1; j < b.nj; ++j) b.y[b.node(0, j)] += dy;
  try {
    build_connectivity(g);
    FAIL() << "a mismatched interface was accepted";
  } catch (const std::runtime_error &e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("mismatched block interface"), std::string::npos) << m;
    EXPECT_NE(m.find("block 1"), std::string::npos) << m;
    EXPECT_NE(m.find("cell ("), std::string::npos) << m;
  }
}
