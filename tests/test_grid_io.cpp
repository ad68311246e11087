// Tests of the grid layer: parabolic-arc H-grid (Kreiselmaier & Laschka 2000
// supersonic case: 2 blocks of 120x30 cells, 60 on each airfoil side),
// formatted Plot3D read/write, grid quality and validity checks.
#include "io/plot3d.hpp"
#include "mesh/grid.hpp"
#include "mesh/grid_quality.hpp"
#include "mesh/hgrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <unistd.h>

using namespace sdeu;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string temp_path(const std::string &name) {
  return ::testing::TempDir() + "sdeu_grid_io_" + std::to_string(::getpid()) + "_" + name;
}

void write_text(const std::string &path, const std::string &text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_bits(const Grid &a, const Grid &b) {
  if (a.dim != b.dim || a.blocks.size() != b.blocks.size()) return false;
  for (std::size_t n = 0; n < a.blocks.size(); ++n) {
    const Block &p = a.blocks[n], &q = b.blocks[n];
    if (p.ni != q.ni || p.nj != q.nj || p.nk != q.nk) return false;
    for (std::size_t m = 0; m < p.node_count(); ++m)
      if (!same_bits(p.x[m], q.x[m]) || !same_bits(p.y[m], q.y[m]) || !same_bits(p.z[m], q.z[m])) return false;
  }
  return true;
}

// Cartesian block of ni x nj (x nk) cells with spacings dx, dy (dz).
Block cartesian(const std::string &name, int ni, int nj, int nk, double dx, double dy, double dz) {
  Block b;
  b.name = name;
  b.resize(ni, nj, nk);
  for (int k = 0; k <= nk; ++k)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) {
        b.x[b.node(i, j, k)] = i * dx;
        b.y[b.node(i, j, k)] = j * dy;
        b.z[b.node(i, j, k)] = nk > 0 ? k * dz : 0.0;
      }
  return b;
}

// Message of the std::runtime_error thrown by f ("" if none).
template <class F> std::string error_of(F f) {
  try { f(); } catch (const std::runtime_error &e) { return e.what(); }
  return "";
}

double surface(double tau, double x) { return 2.0 * tau * x * (1.0 - x); }

} // namespace

TEST(GridNames, KindsAndSides) {
  EXPECT_STREQ(boundary_kind_name(BoundaryKind::Wall), "wall");
  EXPECT_STREQ(boundary_kind_name(BoundaryKind::FarField), "farfield");
  const char *want[6] = {"imin", "imax", "jmin", "jmax", "kmin", "kmax"};
  for (int s = 0; s < 6; ++s) EXPECT_STREQ(block_side_name(BlockSide(s)), want[s]);
}

TEST(HGrid, LayoutAndWallPatches) {
  const HGridOptions opt;
  const Grid g = make_parabolic_h_grid(opt);
  ASSERT_EQ(g.dim, 2);
  ASSERT_EQ(g.blocks.size(), 2u);
  for (const Block &b : g.blocks) {
    EXPECT_TRUE(b.ni == 120 && b.nj == 30 && b.nk == 0);
    EXPECT_EQ(b.x.size(), b.node_count());
    for (double z : b.z) EXPECT_EQ(z, 0.0);
  }
  EXPECT_EQ(g.blocks[0].name, "upper");
  EXPECT_EQ(g.blocks[1].name, "lower");
  ASSERT_EQ(g.patches.size(), 2u);
  const int nup = h_grid_upstream_cells(opt);
  EXPECT_EQ(nup, 30);
  for (int b = 0; b < 2; ++b) {
    const BoundaryPatch &p = g.patches[b];
    EXPECT_EQ(p.block, b);
    EXPECT_EQ(p.side, BlockSide::JMin);
    EXPECT_EQ(p.kind, BoundaryKind::Wall);
    EXPECT_EQ(p.hi[0] - p.lo[0], 60);
    EXPECT_TRUE(p.lo[1] == 0 && p.hi[1] == 1); // the single k layer of a 2D grid
    // The patch covers exactly the cells whose j = 0 face lies on x in [0,1].
    const Block &bl = g.blocks[b];
    for (int i = 0; i < bl.ni; ++i) {
      const double xm = 0.5 * (bl.x[bl.node(i, 0)] + bl.x[bl.node(i + 1, 0)]);
      const bool on = i >= p.lo[0] && i < p.hi[0];
      EXPECT_EQ(on, xm > 0.0 && xm < 1.0) << "block " << b << " i " << i;
    }
  }
  // Domain corners.
  const Block &up = g.blocks[0];
  EXPECT_EQ(up.x[up.node(0, 0)], opt.x_upstream);
  EXPECT_EQ(up.x[up.node(up.ni, 0)], opt.x_downstream);
  EXPECT_EQ(up.y[up.node(0, up.nj)], opt.height);
}

TEST(HGrid, PositiveAreasAndQuality) {
  const Grid g = make_parabolic_h_grid(HGridOptions{});
  EXPECT_NO_THROW(check_grid(g));
  const GridQuality q = assess_grid(g);
  EXPECT_EQ(q.cells, 2u * 120u * 30u);
  EXPECT_EQ(q.nonpositive_cells, 0u);
  EXPECT_GT(q.min_volume, 0.0);
  EXPECT_LT(q.max_skewness, 0.1);
  std::cout << "[ H-grid   ] " << format_grid_quality(q) << "\n";
  // Both blocks together fill the rectangle minus the airfoil.
  const double rect = (2.5 + 1.5) * 2.0 * 3.0;
  EXPECT_NEAR(q.total_volume, rect - 2.0 * 0.03 / 3.0, 1e-4);
}

TEST(HGrid, SurfaceNodesOnTheArc) {
  HGridOptions opt;
  opt.thickness = 0.05;
  const Grid g = make_parabolic_h_grid(opt);
  for (int b = 0; b < 2; ++b) {
    const Block &bl = g.blocks[b];
    const BoundaryPatch &p = g.patches[b];
    const double sign = b == 0 ? 1.0 : -1.0;
    for (int i = p.lo[0]; i <= p.hi[0]; ++i) {
      const double x = bl.x[bl.node(i, 0)], y = bl.y[bl.node(i, 0)];
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
      EXPECT_NEAR(y, sign * surface(opt.thickness, x), 1e-16) << "block " << b << " i " << i;
    }
    // LE and TE nodes sit exactly at (0,0) and (1,0).
    const int ile = b == 0 ? p.lo[0] : p.hi[0], ite = b == 0 ? p.hi[0] : p.lo[0];
    EXPECT_EQ(bl.x[bl.node(ile, 0)], 0.0);
    EXPECT_EQ(bl.x[bl.node(ite, 0)], 1.0);
    EXPECT_TRUE(bl.y[bl.node(ile, 0)] == 0.0 && bl.y[bl.node(ite, 0)] == 0.0);
  }
}

TEST(HGrid, InterfaceNodesBitIdentical) {
  const Grid g = make_parabolic_h_grid(HGridOptions{});
  const Block &up = g.blocks[0], &lo = g.blocks[1];
  const BoundaryPatch &w = g.patches[0];
  int matched = 0;
  for (int i = 0; i <= up.ni; ++i) {
    if (i > w.lo[0] && i < w.hi[0]) continue; // airfoil interior
    const std::size_t a = up.node(i, 0), b = lo.node(lo.ni - i, 0);
    EXPECT_TRUE(same_bits(up.x[a], lo.x[b])) << "i " << i;
    EXPECT_TRUE(same_bits(up.y[a], lo.y[b])) << "i " << i;
    EXPECT_TRUE(same_bits(up.y[a], 0.0)) << "i " << i; // +0.0, not -0.0
    ++matched;
  }
  EXPECT_EQ(matched, 120 - 60 + 2);
}

TEST(HGrid, AirfoilAreaWithinTrapezoidError) {
  // For y = 2 tau x (1-x) the trapezoidal rule on [a,b] errs by exactly
  // (tau/3) h^3 per side, so the surface polygon area is known in closed form.
  const double tau = 0.03;
  const Grid g = make_parabolic_h_grid(HGridOptions{});
  const Block &up = g.blocks[0], &lo = g.blocks[1];
  const BoundaryPatch &w = g.patches[0];
  double area = 0.0, err = 0.0;
  for (int i = w.lo[0]; i < w.hi[0]; ++i) {
    const double x0 = up.x[up.node(i, 0)], x1 = up.x[up.node(i + 1, 0)], h = x1 - x0;
    area += 0.5 * h * (up.y[up.node(i, 0)] + up.y[up.node(i + 1, 0)]);
    err += tau / 3.0 * h * h * h;
  }
  const BoundaryPatch &wl = g.patches[1];
  for (int i = wl.lo[0]; i < wl.hi[0]; ++i) { // lower: i runs TE -> LE
    const double x0 = lo.x[lo.node(i, 0)], x1 = lo.x[lo.node(i + 1, 0)], h = x0 - x1;
    area -= 0.5 * h * (lo.y[lo.node(i, 0)] + lo.y[lo.node(i + 1, 0)]);
    err += tau / 3.0 * h * h * h;
  }
  const double exact = 2.0 * tau / 3.0;
  EXPECT_NEAR(area + err, exact, 1e-15);
  EXPECT_LT(std::fabs(area - exact), 1e-3 * exact);
}

TEST(HGrid, LinesNearlyNormalAtTheWall) {
  const double tau = 0.03;
  const Grid g = make_parabolic_h_grid(HGridOptions{});
  const Block &up = g.blocks[0];
  const BoundaryPatch &w = g.patches[0];
  double worst = 0.0;
  for (int i = w.lo[0] + 1; i < w.hi[0]; ++i) {
    const double x = up.x[up.node(i, 0)];
    const double tx = 1.0, ty = 2.0 * tau * (1.0 - 2.0 * x); // surface tangent
    const double lx = up.x[up.node(i, 1)] - x, ly = up.y[up.node(i, 1)] - up.y[up.node(i, 0)];
    const double c = (tx * lx + ty * ly) / std::hypot(tx, ty) / std::hypot(lx, ly);
    worst = std::max(worst, std::fabs(std::asin(c)) * 180.0 / kPi);
  }
  EXPECT_LT(worst, 0.5); // degrees from normal; plain vertical lines: 3.4
}

TEST(HGrid, BadOptionsThrow) {
  auto msg = [](HGridOptions o) { return error_of([&] { make_parabolic_h_grid(o); }); };
  HGridOptions o;
  o.ni_airfoil = 119;
  EXPECT_NE(msg(o).find("ni"), std::string::npos);
  o = HGridOptions{};
  o.thickness = -0.1;
  EXPECT_NE(msg(o).find("thickness"), std::string::npos);
  o = HGridOptions{};
  o.wall_spacing = 0.0;
  EXPECT_NE(msg(o).find("wall_spacing"), std::string::npos);
  o = HGridOptions{};
  o.x_downstream = 0.5;
  EXPECT_NE(msg(o).find("x_downstream = 0.5"), std::string::npos);
}

TEST(HGrid, CoarseAndNoShearVariantsValid) {
  HGridOptions o;
  o.ni = 24;
  o.ni_airfoil = 12;
  o.nj = 6;
  o.le_spacing = o.te_spacing = 0.1; // larger than uniform: tan branch
  o.orthogonal_blend = 0.0;
  const Grid g = make_parabolic_h_grid(o);
  EXPECT_NO_THROW(check_grid(g));
  EXPECT_EQ(g.patches[0].hi[0] - g.patches[0].lo[0], 12);
}

TEST(Plot3D, RoundTrip2DBitExact) {
  const Grid g = make_parabolic_h_grid(HGridOptions{});
  const std::string path = temp_path("h2d.xyz");
  write_plot3d(g, path);
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  const Grid r = read_plot3d(path);
  EXPECT_TRUE(same_bits(g, r));
  EXPECT_EQ(r.blocks[1].name, "block1");
  EXPECT_TRUE(r.patches.empty());
  EXPECT_TRUE(same_bits(g, read_plot3d(path, 2)));
  std::ifstream f(path);
  int nb, ni, nj;
  f >> nb >> ni >> nj; // node counts in the file
  EXPECT_TRUE(nb == 2 && ni == 121 && nj == 31);
  std::remove(path.c_str());
}

TEST(Plot3D, RoundTrip3DBitExact) {
  Grid g;
  g.dim = 3;
  g.blocks.push_back(cartesian("a", 3, 2, 2, 1.0 / 3.0, 0.1, 0.7));
  g.blocks.push_back(cartesian("b", 2, 2, 1, 0.1, 0.2, 0.3));
  Block &b = g.blocks[1];
  b.x[1] = -1.2345678901234567e-300;
  b.y[2] = 6.02214076e23;
  b.z[3] = -0.0;
  b.z[4] = std::nextafter(1.0, 2.0);
  const std::string path = temp_path("small3d.xyz");
  write_plot3d(g, path);
  const Grid r = read_plot3d(path);
  ASSERT_EQ(r.dim, 3);
  EXPECT_TRUE(same_bits(g, r));
  // Overwriting an existing file replaces it completely.
  g.blocks.pop_back();
  write_plot3d(g, path);
  EXPECT_EQ(read_plot3d(path, 3).blocks.size(), 1u);
  std::remove(path.c_str());
}

TEST(Plot3D, SingleBlockWholeFiles) {
  const std::string p2 = temp_path("whole2d.xyz"), p3 = temp_path("whole3d.xyz");
  write_text(p2, "3 2\n0 1 2  0 1 2\n0 0 0\n1.5D+00 1.5d0 +1.5E0\n");
  const Grid g = read_plot3d(p2);
  ASSERT_EQ(g.dim, 2);
  ASSERT_EQ(g.blocks.size(), 1u);
  EXPECT_TRUE(g.blocks[0].ni == 2 && g.blocks[0].nj == 1 && g.blocks[0].nk == 0);
  EXPECT_EQ(g.blocks[0].x[4], 1.0);
  EXPECT_EQ(g.blocks[0].y[5], 1.5);
  write_text(p3, "2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 1 0 0 1 1\n0 0 0 0 1 1 1 1\n");
  const Grid h = read_plot3d(p3);
  ASSERT_EQ(h.dim, 3);
  EXPECT_EQ(h.blocks[0].nk, 1);
  EXPECT_EQ(h.blocks[0].z[7], 1.0);
  EXPECT_NEAR(assess_grid(h).min_volume, 1.0, 1e-15);
  // The 3D file read as 2D fits no 2D layout.
  EXPECT_NE(error_of([&] { read_plot3d(p3, 2); }).find("do not fit"), std::string::npos);
  std::remove(p2.c_str());
  std::remove(p3.c_str());
}

TEST(Plot3D, MalformedFilesThrowNamingTheFile) {
  const std::string good = "1\n2 2\n0 1 0 1\n0 0 1 1\n";
  struct Case {
    const char *name, *text, *expect;
  };
  const Case cases[] = {
      {"truncated.xyz", "1\n2 2\n0 1 0 1\n0 0 1\n", "too few"},
      {"word.xyz", "1\n2 2\n0 1 0 1\n0 0 abc 1\n", "token #10 ('abc', line 4) is not a number"},
      {"toomany.xyz", "1\n2 2\n0 1 0 1\n0 0 1 1 7\n", "too many"},
      {"nan.xyz", "1\n2 2\n0 1 0 1\n0 0 nan 1\n", "non-finite y coordinate"},
      {"inf.xyz", "1\n2 2\n0 1 inf 1\n0 0 1 1\n", "node (0,1)"},
      {"onenode.xyz", "1\n1 3\n0 1 2\n0 0 0\n", "1 node in i"},
      {"badcount.xyz", "1\n2.5 2\n0 1 0 1\n0 0 1 1\n", "not a positive integer"},
      {"empty.xyz", " \n", "no numbers"},
  };
  for (const Case &c : cases) {
    const std::string path = temp_path(c.name);
    write_text(path, c.text);
    const std::string m = error_of([&] { read_plot3d(path); });
    EXPECT_NE(m.find(path), std::string::npos) << c.name << ": " << m;
    EXPECT_NE(m.find(c.expect), std::string::npos) << c.name << ": " << m;
    std::remove(path.c_str());
  }
  const std::string missing = temp_path("does_not_exist.xyz");
  EXPECT_NE(error_of([&] { read_plot3d(missing); }).find(missing), std::string::npos);
  const std::string ok = temp_path("good.xyz");
  write_text(ok, good);
  EXPECT_NO_THROW(read_plot3d(ok));
  EXPECT_NE(error_of([&] { read_plot3d(ok, 4); }).find("dim_hint"), std::string::npos);
  std::remove(ok.c_str());
}

TEST(Plot3D, WriteFailureLeavesExistingFile) {
  const std::string path = temp_path("keep.xyz");
  write_text(path, "1\n2 2\n0 1 0 1\n0 0 1 1\n");
  Grid bad;
  bad.blocks.push_back(cartesian("nan", 1, 1, 0, 1.0, 1.0, 0.0));
  bad.blocks[0].x[3] = NAN;
  EXPECT_NE(error_of([&] { write_plot3d(bad, path); }).find(path), std::string::npos);
  EXPECT_EQ(read_plot3d(path).blocks[0].x[3], 1.0);
  EXPECT_NE(error_of([&] { write_plot3d(bad, "/nonexistent-dir/x.xyz"); }).find("/nonexistent-dir/x.xyz"),
            std::string::npos);
  std::remove(path.c_str());
}

TEST(GridQuality, UniformCartesian2D) {
  Grid g;
  g.blocks.push_back(cartesian("box", 10, 5, 0, 0.1, 0.05, 0.0));
  const GridQuality q = assess_grid(g);
  EXPECT_EQ(q.cells, 50u);
  EXPECT_NEAR(q.max_skewness, 0.0, 1e-14);
  EXPECT_NEAR(q.max_aspect_ratio, 2.0, 1e-12);
  EXPECT_NEAR(q.min_volume, 0.005, 1e-15);
  EXPECT_NEAR(q.max_volume, 0.005, 1e-15);
  EXPECT_EQ(q.worst_block, 0);
  EXPECT_NO_THROW(check_grid(g));
}

TEST(GridQuality, Cartesian3DAndParallelepiped) {
  Grid g;
  g.dim = 3;
  g.blocks.push_back(cartesian("box", 4, 3, 2, 0.5, 0.25, 1.0));
  GridQuality q = assess_grid(g);
  EXPECT_NEAR(q.max_skewness, 0.0, 1e-14);
  EXPECT_NEAR(q.max_aspect_ratio, 4.0, 1e-12);
  EXPECT_NEAR(q.min_volume, 0.125, 1e-15);
  EXPECT_NO_THROW(check_grid(g));
  // Shear x += 0.5 y: volume unchanged, corner angles 90 +- atan(0.5).
  for (std::size_t n = 0; n < g.blocks[0].node_count(); ++n) g.blocks[0].x[n] += 0.5 * g.blocks[0].y[n];
  q = assess_grid(g);
  EXPECT_NEAR(q.min_volume, 0.125, 1e-14);
  EXPECT_NEAR(q.max_volume, 0.125, 1e-14);
  EXPECT_NEAR(q.max_skewness, std::atan(0.5) * 180.0 / kPi / 90.0, 1e-12);
  EXPECT_NO_THROW(check_grid(g));
}

TEST(GridQuality, CheckGridNamesInvertedCell) {
  Grid g;
  g.blocks.push_back(cartesian("upper", 4, 3, 0, 1.0, 1.0, 0.0));
  g.blocks.push_back(cartesian("lower", 4, 3, 0, 1.0, 1.0, 0.0));
  Block &b = g.blocks[1];
  // Corner node (4,3) belongs to cell (3,2) only; pull it past the opposite corner.
  b.x[b.node(4, 3)] = 2.5;
  b.y[b.node(4, 3)] = 1.5;
  const std::string m = error_of([&] { check_grid(g); });
  EXPECT_NE(m.find("block 1 'lower'"), std::string::npos) << m;
  EXPECT_NE(m.find("cell (3,2)"), std::string::npos) << m;
  EXPECT_NE(m.find("negative area -0.5"), std::string::npos) << m;
  const GridQuality q = assess_grid(g);
  EXPECT_EQ(q.nonpositive_cells, 1u);
  EXPECT_EQ(q.worst_block, 1);
  EXPECT_EQ(q.min_volume_cell.i, 3);
  EXPECT_EQ(q.min_volume_cell.j, 2);
}

TEST(GridQuality, CheckGridNamesNonConvexCell) {
  Grid g;
  g.blocks.push_back(cartesian("dart", 2, 2, 0, 1.0, 1.0, 0.0));
  Block &b = g.blocks[0];
  b.x[b.node(2, 2)] = 1.3; // cell (1,1) becomes an arrowhead: positive area,
  b.y[b.node(2, 2)] = 1.3; // reflex corner at node (2,2)
  EXPECT_GT(cell_volume(b, 2, 1, 1), 0.0);
  const std::string m = error_of([&] { check_grid(g); });
  EXPECT_NE(m.find("block 0 'dart' cell (1,1)"), std::string::npos) << m;
  EXPECT_NE(m.find("non-convex"), std::string::npos) << m;
  EXPECT_NE(m.find("node (2,2)"), std::string::npos) << m;
}

TEST(GridQuality, CheckGridArraySizes) {
  Grid g;
  g.blocks.push_back(cartesian("short", 2, 2, 0, 1.0, 1.0, 0.0));
  g.blocks[0].y.pop_back();
  const std::string m = error_of([&] { check_grid(g); });
  EXPECT_NE(m.find("block 0 'short'"), std::string::npos) << m;
  EXPECT_NE(m.find("coordinate array y has 8 entries, node_count() is 9"), std::string::npos) << m;
  EXPECT_THROW(assess_grid(g), std::runtime_error);
}
