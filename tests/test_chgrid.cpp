// The C-H wing grid (mesh/chgrid.hpp) on a coarse LANN wing: valid cells,
// far field >= 10 root chords away, the tip sheet and the wake matched as
// interior faces, the wall's projected area twice the planform area, the
// symmetry plane at y = 0, and free-stream preservation (issue 15, item 9).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lann_for_tests.hpp"
#include "mesh/chgrid.hpp"
#include "mesh/connectivity.hpp"
#include "mesh/geometry.hpp"
#include "mesh/grid_quality.hpp"
#include "mesh/motion_modes.hpp"
#include "physics/residual.hpp"
#include "physics/scalar.hpp"

using namespace sdeu;

namespace {

const Wing &lann() { return test_grids::lann_wing(); }

CHGridOptions coarse_options() {
  CHGridOptions o = test_grids::lann_options(40, 8, 8, 10, 6, 0.01, 0.02, 0.02);
  o.root_spacing = 0.1;
  o.tip_spacing = 0.05;
  return o;
}

const Grid &coarse_grid() {
  static const Grid g = make_ch_grid(lann(), coarse_options());
  return g;
}

} // namespace

TEST(TwoSidedDistribution, EndSpacingsAndCount) {
  const std::vector<double> t = two_sided_distribution(28, 0.04, 0.01, 1.0);
  ASSERT_EQ(t.size(), 29u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.0);
  for (std::size_t q = 1; q < t.size(); ++q) EXPECT_GT(t[q], t[q - 1]);
  // the first and last cells are the asked sizes to O(g) (h(η) grows by g per unit η)
  EXPECT_NEAR(t[1], 0.04, 0.01);
  EXPECT_NEAR(1.0 - t[27], 0.01, 0.003);
  // neighbouring cells: ratio below 1.25 (smooth)
  for (std::size_t q = 2; q < t.size(); ++q) {
    const double r = (t[q] - t[q - 1]) / (t[q - 1] - t[q - 2]);
    EXPECT_LT(std::max(r, 1 / r), 1.25) << q;
  }
}

TEST(CHGrid, ValidCellsAndSymmetryPlane) {
  const Grid &g = coarse_grid();
  ASSERT_EQ(g.dim, 3);
  ASSERT_EQ(g.blocks.size(), 1u);
  const Block &b = g.blocks[0];
  EXPECT_EQ(b.ni, 40);
  EXPECT_EQ(b.nj, 8);
  EXPECT_EQ(b.nk, 10);
  EXPECT_NO_THROW(check_grid(g));
  const GridQuality q = assess_grid(g);
  EXPECT_EQ(q.nonpositive_cells, 0u);
  EXPECT_GT(q.min_volume, 0.0);
  for (int j = 0; j <= b.nj; ++j)
    for (int i = 0; i <= b.ni; ++i) EXPECT_EQ(b.y[b.node(i, j, 0)], 0.0);
  // semispan in root chords 1/0.3606, the spanwise far field semispan + 20
  EXPECT_DOUBLE_EQ(b.y[b.node(0, 0, 6)], 1.0 / 0.3606);
  EXPECT_DOUBLE_EQ(b.y[b.node(0, 0, 10)], 1.0 / 0.3606 + 20.0);
  // the root leading edge at the origin: the grid is in root chords from it
  EXPECT_NEAR(b.x[b.node(20, 0, 0)], 0.0, 1e-9); // the spline's minimum x
  EXPECT_NEAR(b.z[b.node(20, 0, 0)], 0.02072, 1e-5); // the LANN root section's z/c at its nose
}

TEST(CHGrid, SheetAndWakeAreInteriorFaces) {
  const Grid &g = coarse_grid();
  const Block &b = g.blocks[0];
  const Connectivity conn = build_connectivity(g);
  const int ni = 40, ni_wake = 8, nk = 10, nk_wing = 6;
  // a j-min face: its four nodes on j = 0 (one block: global node id = block node id)
  auto on_jmin = [&](const Face &f) {
    for (int a = 0; a < 4; ++a)
      if ((f.node[a] / (b.ni + 1)) % (b.nj + 1) != 0) return false;
    return true;
  };
  int sheet = 0, wake = 0, wing_cut = 0;
  for (std::size_t f = 0; f < conn.interior_faces; ++f) {
    if (!on_jmin(conn.faces[f])) continue;
    const CellIndex L = conn.cell_index[conn.faces[f].cell[1]], R = conn.cell_index[conn.faces[f].cell[2]];
    EXPECT_EQ(L.i + R.i, ni - 1); // upper cell i faces lower cell ni − 1 − i
    EXPECT_EQ(L.k, R.k);
    const bool wing_range = L.i >= ni_wake && L.i < ni - ni_wake;
    (wing_range ? (L.k >= nk_wing ? sheet : wing_cut) : wake)++;
  }
  EXPECT_EQ(sheet, (ni - 2 * ni_wake) / 2 * (nk - nk_wing));
  EXPECT_EQ(wake, ni_wake * nk);
  EXPECT_EQ(wing_cut, 0);
  // boundary faces: the wall on the wing, the symmetry plane whole, no j-min far field
  std::size_t wall = 0, sym = 0, jmin_far = 0;
  for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f) {
    const Face &fc = conn.faces[f];
    if (fc.boundary == int(BoundaryKind::Wall)) ++wall;
    if (fc.boundary == int(BoundaryKind::Symmetry)) ++sym;
    if (fc.boundary == int(BoundaryKind::FarField) && on_jmin(fc)) ++jmin_far;
  }
  EXPECT_EQ(wall, std::size_t(ni - 2 * ni_wake) * nk_wing);
  EXPECT_EQ(sym, std::size_t(ni) * b.nj);
  EXPECT_EQ(jmin_far, 0u);
  EXPECT_EQ(conn.faces.size() - conn.interior_faces,
            wall + sym + std::size_t(ni) * nk /*jmax*/ + 2 * std::size_t(b.nj) * nk /*imin, imax*/ +
                std::size_t(ni) * b.nj /*kmax*/);
}

TEST(CHGrid, FarFieldTenRootChordsAway) {
  const Grid &g = coarse_grid();
  const Connectivity conn = build_connectivity(g);
  const std::vector<double> X = gather_coordinates(g);
  std::vector<int> wall_nodes, far_nodes;
  for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f)
    for (int a = 0; a < 4; ++a) {
      if (conn.faces[f].boundary == int(BoundaryKind::Wall)) wall_nodes.push_back(conn.faces[f].node[a]);
      if (conn.faces[f].boundary == int(BoundaryKind::FarField)) far_nodes.push_back(conn.faces[f].node[a]);
    }
  // distance of the far field from the wing's surface nodes
  double dmin = 1e300;
  for (int a : far_nodes)
    for (int w : wall_nodes) {
      const double d = std::hypot(X[3 * a] - X[3 * w], X[3 * a + 1] - X[3 * w + 1], X[3 * a + 2] - X[3 * w + 2]);
      if (d < dmin) dmin = d;
      if (d < 10.0) break;
    }
  std::printf("far field: %.3f root chords from the wing at least\n", dmin);
  EXPECT_GE(dmin, 10.0);
}

TEST(CHGrid, WallProjectedAreaIsTwiceThePlanform) {
  const Grid &g = coarse_grid();
  const Connectivity conn = build_connectivity(g);
  const std::vector<double> X = gather_coordinates(g);
  double projected = 0.0;
  for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f)
    if (conn.faces[f].boundary == int(BoundaryKind::Wall))
      projected += std::abs(face_area_vector(conn, conn.faces[f], X.data())[2]);
  const double cr = lann().root_chord(), planform = lann().planform_area() / (cr * cr);
  // The sections' x/c runs from the leading edge (x/c = 0) to the closed trailing
  // edge (x/c = 1): the projected chord is the chord, the planform edges are straight
  // between stations and the faces are bilinear, so upper and lower surface (tip cap
  // included) each project exactly onto the planform, up to the leading edge's x
  // (the spline's minimum, within 1e-4 c of 0) and the spanwise faceting of the
  // stations' twist between defining sections (cos θ − 1 below 1e-3 at 2.5°):
  // within 0.1 %.
  std::printf("wall projected area / (2 planform area) = %.6f\n", projected / (2.0 * planform));
  EXPECT_NEAR(projected / (2.0 * planform), 1.0, 1e-3);
}

// The coarse LANN grid with its wall made far field (uniform flow crosses it
// unchanged), and the Mach 0.82 free stream at 3° on it.
Grid open_grid() {
  Grid g = coarse_grid();
  for (auto &p : g.patches)
    if (p.kind == BoundaryKind::Wall) p.kind = BoundaryKind::FarField;
  return g;
}
Scheme<3> free_stream_scheme(const Connectivity &conn, const std::vector<double> &X) {
  Scheme<3> s;
  s.q_inf = free_stream_state<3>(0.82, 3.0 * M_PI / 180.0, 0.0, s.gas);
  set_limiter_scale<3>(s, conn, X, 1.0);
  return s;
}

TEST(CHGrid, FreeStreamPreserved) {
  // the wall made far field: uniform flow crosses it unchanged, so the residual of the
  // free stream tests the metrics (closed cells of bilinear faces), the wake and the tip
  // sheet cuts, the symmetry plane (flow parallel to it) and the far field
  const Grid g = open_grid();
  const Connectivity conn = build_connectivity(g);
  const std::vector<double> X = gather_coordinates(g);
  const Geometry<double> geo = compute_geometry(conn, X.data());
  const Scheme<3> s = free_stream_scheme(conn, X);
  const std::vector<double> q = uniform_state<3>(conn, s.q_inf);
  std::vector<double> R(q.size());
  residual<3>(conn, s, geo, q.data(), R.data());
  // relative to the flux through a cell's faces: max over cells of Σ|S_f| · (p + ρ|V|²)
  std::vector<double> face_sum(conn.cells, 0.0);
  for (std::size_t f = 0; f < conn.faces.size(); ++f) {
    const auto &S = geo.area[f];
    const double a = std::sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2]);
    for (int side = 1; side <= 2; ++side)
      if (conn.faces[f].cell[side] >= 0) face_sum[conn.faces[f].cell[side]] += a;
  }
  const double flux_scale = 1.0 / 1.4 + 0.82 * 0.82;
  double rel = 0.0;
  for (std::size_t c = 0; c < conn.cells; ++c)
    for (int m = 0; m < 5; ++m) rel = std::max(rel, std::abs(R[5 * c + m]) / (face_sum[c] * flux_scale));
  std::printf("free stream: max relative residual %.3e\n", rel);
  EXPECT_LT(rel, 1e-12);
  // with the wall a wall, the same state leaves a residual: the test can fail
  const Connectivity wall_conn = build_connectivity(coarse_grid());
  const Geometry<double> wall_geo = compute_geometry(wall_conn, X.data());
  residual<3>(wall_conn, s, wall_geo, q.data(), R.data());
  double rmax = 0.0;
  for (double r : R) rmax = std::max(rmax, std::abs(r));
  EXPECT_GT(rmax, 1e-6);
}

// The free stream on the deforming C-H grid: the wall made far field and the
// grid moving with the pitch mode's blended perturbation (the wall, the tip
// sheet and wake cuts, the symmetry plane and the far field all moving or
// held), uniform flow is a solution of the moving-grid equations
// d(Vq)/dt + R(q; x, ẋ) = 0 exactly when Σ_f ẋ_f·S_f = dV/dt per cell (the
// discrete GCL): q̄ dV/dt + R(q̄; x, ẋ) = 0 to round-off, dV/dt by forward AD
// of the cell volumes along ẋ.
TEST(CHGrid, FreeStreamPreservedOnTheDeformingGrid) {
  const Grid wing = coarse_grid();
  const Connectivity wall_conn = build_connectivity(wing);
  const std::vector<double> X = gather_coordinates(wing);
  const std::vector<double> Xdot = grid_perturbation(wall_conn, X, parse_mode("pitch", 0.621, 0.75), DeformationOptions{});
  const Connectivity conn = build_connectivity(open_grid());
  const Geometry<double> geo = compute_geometry(conn, X.data(), Xdot.data());
  const Scheme<3> s = free_stream_scheme(conn, X);
  const std::vector<double> q = uniform_state<3>(conn, s.q_inf);
  std::vector<double> R(q.size());
  residual<3>(conn, s, geo, q.data(), R.data());
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  std::vector<Dual> Xd(X.size());
  for (std::size_t n = 0; n < X.size(); ++n) {
    Xd[n] = Dual(X[n]);
    Xd[n].derivatives()[0] = Xdot[n];
  }
  double worst = 0.0, motion = 0.0;
  for (std::size_t c = 0; c < conn.cells; ++c) {
    const double dVdt = cell_volume(conn, c, Xd.data()).derivatives()[0];
    motion = std::max(motion, std::abs(dVdt));
    for (int m = 0; m < 5; ++m) worst = std::max(worst, std::abs(R[5 * c + m] + s.q_inf[m] * dVdt) / std::max(1.0, s.q_inf[m]));
  }
  std::printf("deforming C-H grid: max |q dV/dt + R| %.3e, max |dV/dt| %.3e\n", worst, motion);
  EXPECT_GT(motion, 1e-4); // the grid does move
  EXPECT_LT(worst, 1e-12 * (1.0 + motion));
}
