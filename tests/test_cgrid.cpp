// Tests of the airfoil geometry (NACA 4-digit formula, closure point, spline
// accuracy, NACA 64A010 data, Selig files) and of the C-grid generator
// (validity, surface fidelity, wall orthogonality and first-cell height,
// bit-identical wake cut, far-field distance, wall patch).
//
// The NACA 0012 reference below is written independently of airfoil.cpp, in
// the parameter u = √x, in which y = ±0.6·g(u) is smooth through the nose.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "mesh/airfoil.hpp"
#include "mesh/cgrid.hpp"

#ifndef SDEU_DATA_DIR
#define SDEU_DATA_DIR "data"
#endif

using namespace sdeu;

namespace {

constexpr double kClosure = 1.0089304; // Vassberg & Jameson (2010)

double g12(double u) { // y_t/(5t) as a function of u = √x
  const double x = u * u;
  return 0.2969 * u - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1015 * x * x * x * x;
}
double dg12(double u) {
  return 0.2969 - 0.2520 * u - 1.4064 * std::pow(u, 3) + 1.7058 * std::pow(u, 5) - 0.8120 * std::pow(u, 7);
}

// Foot point on the analytic NACA 0012 surface (closed at x = kClosure):
// distance, and the outward unit normal there.
struct Foot { double dist, nx, ny; };
Foot naca0012_foot(double px, double py) {
  const double sgn = py < 0 ? -1.0 : 1.0, qy = std::abs(py), umax = std::sqrt(kClosure + 1e-7);
  auto d2 = [&](double u) { return std::pow(u * u - px, 2) + std::pow(0.6 * g12(u) - qy, 2); };
  const double u0 = std::sqrt(std::max(px, 0.0));
  double a = std::max(0.0, u0 - 0.05), b = std::min(umax, u0 + 0.05);
  for (int it = 0; it < 200; ++it) { // golden section
    const double c = b - 0.618033988749895 * (b - a), d = a + 0.618033988749895 * (b - a);
    (d2(c) < d2(d) ? b : a) = (d2(c) < d2(d) ? d : c);
  }
  const double u = 0.5 * (a + b), tx = 2 * u, ty = 0.6 * dg12(u), tl = std::hypot(tx, ty);
  return {std::sqrt(d2(u)), -ty / tl, sgn * tx / tl}; // upper: tangent turned +90°; lower mirrored
}

double cell_area(const Block &b, int i, int j) {
  const std::size_t n0 = b.node(i, j), n1 = b.node(i + 1, j), n2 = b.node(i + 1, j + 1), n3 = b.node(i, j + 1);
  return 0.5 * ((b.x[n2] - b.x[n0]) * (b.y[n3] - b.y[n1]) - (b.x[n3] - b.x[n1]) * (b.y[n2] - b.y[n0]));
}

// Every cell positive and convex (all four corner cross products > 0).
void expect_valid(const Grid &g, const std::string &what) {
  ASSERT_EQ(g.dim, 2) << what;
  ASSERT_EQ(g.blocks.size(), 1u) << what;
  const Block &b = g.blocks[0];
  ASSERT_EQ(b.nk, 0) << what;
  ASSERT_EQ(b.x.size(), b.node_count()) << what;
  int bad = 0;
  double amin = 1e300;
  for (int j = 0; j < b.nj; ++j)
    for (int i = 0; i < b.ni; ++i) {
      amin = std::min(amin, cell_area(b, i, j));
      const std::size_t c[4] = {b.node(i, j), b.node(i + 1, j), b.node(i + 1, j + 1), b.node(i, j + 1)};
      for (int k = 0; k < 4; ++k) {
        const std::size_t p = c[(k + 3) % 4], q = c[k], r = c[(k + 1) % 4];
        const double cr = (b.x[q] - b.x[p]) * (b.y[r] - b.y[q]) - (b.y[q] - b.y[p]) * (b.x[r] - b.x[q]);
        if (!(cr > 0)) ++bad;
      }
    }
  EXPECT_GT(amin, 0.0) << what;
  EXPECT_EQ(bad, 0) << what << ": non-convex corners";
  for (double z : b.z) ASSERT_EQ(z, 0.0) << what;
}

std::string temp_path(const std::string &name) {
  const char *t = std::getenv("TMPDIR");
  return std::string(t ? t : "/tmp") + "/" + name;
}

// Selig file of the NACA 0012 formula on x ∈ [0,1] (blunt, 0.126 %c base).
std::string write_selig_0012(const std::string &name) {
  const std::string path = temp_path(name);
  std::ofstream f(path);
  f << "NACA 0012 from the formula\n";
  const int n = 80;
  for (int k = n; k >= 0; --k) {
    const double x = 0.5 * (1 - std::cos(M_PI * k / n));
    f << x << " " << 0.6 * g12(std::sqrt(x)) << "\n";
  }
  for (int k = 1; k <= n; ++k) {
    const double x = 0.5 * (1 - std::cos(M_PI * k / n));
    f << x << " " << -0.6 * g12(std::sqrt(x)) << "\n";
  }
  return path;
}

} // namespace

TEST(Airfoil, Naca0012ClosurePoint) {
  EXPECT_NEAR(naca4_closure_x(), kClosure, 1e-6);
  EXPECT_NEAR(naca4_thickness_shape(naca4_closure_x()), 0.0, 1e-14);
  const AirfoilGeometry g = make_airfoil("naca0012", true, SDEU_DATA_DIR);
  EXPECT_NEAR(g.te_x, kClosure, 1e-6);
  EXPECT_EQ(g.te_y, 0.0);
  EXPECT_TRUE(g.sharp_te);
  EXPECT_EQ(g.size(), 801u);
  EXPECT_EQ(g.x.front(), g.x.back());
  EXPECT_EQ(g.y.front(), g.y.back());
  const auto le = g.point(g.s_le);
  EXPECT_NEAR(le[0], 0.0, 1e-15);
  EXPECT_NEAR(le[1], 0.0, 1e-15);
  // Order: TE → lower surface → LE → upper surface → TE.
  EXPECT_LT(g.point(0.25)[1], 0.0);
  EXPECT_GT(g.point(0.75)[1], 0.0);
}

TEST(Airfoil, SplineReproducesNaca0012) {
  const AirfoilGeometry g = make_airfoil("naca0012", true, SDEU_DATA_DIR);
  double worst = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const auto p = g.point(k / 20000.0);
    worst = std::max(worst, naca0012_foot(p[0], p[1]).dist);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(Airfoil, CubicSplineEndConditions) {
  std::vector<double> t, v;
  for (int k = 0; k <= 8; ++k) { t.push_back(0.3 * k * k); v.push_back(std::pow(t.back(), 3) - t.back()); }
  const CubicSpline nak(t, v); // not-a-knot reproduces cubics exactly
  for (double q : {0.05, 1.0, 7.7, 19.0}) EXPECT_NEAR(nak.value(q), q * q * q - q, 1e-9 * (1 + q * q * q));
  const CubicSpline nat(t, v, CubicSpline::End::Natural);
  EXPECT_NEAR(nat.value(t[3]), v[3], 1e-12);
  EXPECT_THROW(CubicSpline({0.0, 1.0, 1.0}, {0.0, 1.0, 2.0}), std::runtime_error);
}

TEST(Airfoil, BluntNaca0012HasBase) {
  const AirfoilGeometry g = make_airfoil("NACA0012", false, SDEU_DATA_DIR);
  EXPECT_FALSE(g.sharp_te);
  EXPECT_EQ(g.te_x, 1.0);
  EXPECT_EQ(g.breaks.size(), 4u);
  EXPECT_NEAR(g.y[1], -0.6 * g12(1.0), 1e-15); // lower base corner, half base 0.126 %c
}

TEST(Airfoil, Naca64a010) {
  const AirfoilGeometry g = make_airfoil("naca64a010", true, SDEU_DATA_DIR);
  EXPECT_EQ(g.te_x, 1.0);
  EXPECT_EQ(g.te_y, 0.0);
  double ymax = 0.0, xmax = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k)
    if (g.y[k] > ymax) { ymax = g.y[k]; xmax = g.x[k]; }
  EXPECT_NEAR(ymax, 0.04995 - 0.4 * 0.00021, 2e-4); // 10 % thick near 40 % chord
  EXPECT_NEAR(xmax, 0.4, 0.03);
  const AirfoilGeometry blunt = make_airfoil("naca64a010", false, SDEU_DATA_DIR);
  EXPECT_NEAR(blunt.y[1], -0.00021, 1e-12);
  EXPECT_THROW(make_airfoil("naca64a010", true, "/nonexistent"), std::runtime_error);
}

TEST(Airfoil, BadSpecsThrow) {
  EXPECT_THROW(make_airfoil("naca0000", true, SDEU_DATA_DIR), std::runtime_error);
  EXPECT_THROW(make_airfoil("naca2012", true, SDEU_DATA_DIR), std::runtime_error); // camber at x = 0
  try {
    make_airfoil(temp_path("sdeu_no_such_airfoil.dat"), true, SDEU_DATA_DIR);
    FAIL() << "no throw for a missing file";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("sdeu_no_such_airfoil.dat"), std::string::npos) << e.what();
  }
}

TEST(Airfoil, MalformedSeligThrowsWithFileAndLine) {
  const std::string path = temp_path("sdeu_bad_selig.dat");
  {
    std::ofstream f(path);
    f << "BAD\n1.0 0.0\n0.5 0.05\n0.0 zero\n0.5 -0.05\n1.0 0.0\n";
  }
  try {
    make_airfoil(path, true, SDEU_DATA_DIR);
    FAIL() << "no throw for a malformed file";
  } catch (const std::runtime_error &e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("line 4"), std::string::npos) << m;
  }
  {
    std::ofstream f(path);
    f << "SHORT\n1.0 0.0\n0.5 0.05\n0.0 0.0\n0.5 -0.05\n1.0 0.0\n";
  }
  try {
    make_airfoil(path, true, SDEU_DATA_DIR);
    FAIL() << "no throw for 5 points";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

class Naca0012Grid : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    foil_ = new AirfoilGeometry(make_airfoil("naca0012", true, SDEU_DATA_DIR));
    const auto t0 = std::chrono::steady_clock::now();
    grid_ = new Grid(make_c_grid(*foil_, CGridOptions{}));
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() { delete grid_; delete foil_; }
  static AirfoilGeometry *foil_;
  static Grid *grid_;
  static double seconds_;
  const CGridOptions o_{};
};
AirfoilGeometry *Naca0012Grid::foil_ = nullptr;
Grid *Naca0012Grid::grid_ = nullptr;
double Naca0012Grid::seconds_ = 0.0;

TEST_F(Naca0012Grid, ShapeAreasAndPatch) {
  expect_valid(*grid_, "naca0012");
  const Block &b = grid_->blocks[0];
  EXPECT_EQ(b.ni, 180);
  EXPECT_EQ(b.nj, 30);
  ASSERT_EQ(grid_->patches.size(), 1u);
  const BoundaryPatch &p = grid_->patches[0];
  EXPECT_EQ(p.block, 0);
  EXPECT_EQ(p.side, BlockSide::JMin);
  EXPECT_EQ(p.kind, BoundaryKind::Wall);
  EXPECT_EQ(p.lo[0], 20);
  EXPECT_EQ(p.hi[0], 160);
  std::printf("[ info ] 180x30 NACA 0012 C-grid in %.3f s\n", seconds_);
}

TEST_F(Naca0012Grid, SurfaceNodesOnAnalyticSurface) {
  const Block &b = grid_->blocks[0];
  double worst = 0.0;
  for (int i = c_grid_te_lower(o_); i <= c_grid_te_upper(o_); ++i)
    worst = std::max(worst, naca0012_foot(b.x[b.node(i, 0)], b.y[b.node(i, 0)]).dist);
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(b.x[b.node(c_grid_te_lower(o_), 0)], foil_->te_x);
  EXPECT_EQ(b.x[b.node(c_grid_te_upper(o_), 0)], foil_->te_x);
}

// The wall control drives the first cell r(i,1) − r(i,0) to S·n, n the
// normal of the discrete surface line (central difference), which differs
// from the analytic normal by O(Δs²) only. Within te_normal_blend (and a
// camber/wedge-dependent extension, 0.052 c here) of the sharp TE the wanted
// direction deliberately turns to the wake normal; those nodes are left out.
// Tolerance 1° (the residual is the convergence tolerance of the iteration);
// 5° is the usual requirement for flux accuracy at the wall.
TEST_F(Naca0012Grid, WallOrthogonalityAndFirstCellHeight) {
  const Block &b = grid_->blocks[0];
  double worst_angle = 0.0, worst_height = 0.0;
  int counted = 0;
  for (int i = c_grid_te_lower(o_) + 1; i < c_grid_te_upper(o_); ++i) {
    const double x0 = b.x[b.node(i, 0)], y0 = b.y[b.node(i, 0)];
    const double dx = b.x[b.node(i, 1)] - x0, dy = b.y[b.node(i, 1)] - y0;
    const Foot f = naca0012_foot(x0, y0);
    const double h = dx * f.nx + dy * f.ny; // height of the first node above the wall
    worst_height = std::max(worst_height, std::abs(h / o_.wall_spacing - 1));
    if (x0 > foil_->te_x - 0.07) continue;
    const double ang = std::acos(std::min(1.0, h / std::hypot(dx, dy))) * 180 / M_PI;
    worst_angle = std::max(worst_angle, ang);
    ++counted;
  }
  std::printf("[ info ] %d surface nodes: max orthogonality deviation %.4f deg, first-cell height within %.3f %%\n",
              counted, worst_angle, 100 * worst_height);
  EXPECT_GT(counted, 100);
  EXPECT_LT(worst_angle, 1.0);
  EXPECT_LT(worst_height, 0.10);
}

TEST_F(Naca0012Grid, WakeCutBitIdentical) {
  const Block &b = grid_->blocks[0];
  for (int i = 0; i <= c_grid_te_lower(o_); ++i) {
    EXPECT_EQ(b.x[b.node(i, 0)], b.x[b.node(b.ni - i, 0)]) << "i = " << i;
    EXPECT_EQ(b.y[b.node(i, 0)], b.y[b.node(b.ni - i, 0)]) << "i = " << i;
  }
  EXPECT_NEAR(b.x[b.node(0, 0)], foil_->te_x + 20.0, 1e-12);
}

TEST_F(Naca0012Grid, FarFieldAt20Chords) {
  const Block &b = grid_->blocks[0];
  const double cx = 0.5 * foil_->te_x; // mid-chord (LE at x = 0)
  for (int i = 0; i <= b.ni; ++i) {
    const double x = b.x[b.node(i, b.nj)], y = b.y[b.node(i, b.nj)];
    if (x < cx - 1e-9) EXPECT_NEAR(std::hypot(x - cx, y), 20.0, 1e-9) << "i = " << i;
    else EXPECT_NEAR(std::abs(y), 20.0, 1e-9) << "i = " << i;
    EXPECT_GE(std::hypot(x - cx, y), 20.0 - 1e-9);
  }
  for (int j = 0; j <= b.nj; ++j) { // outflow lines
    EXPECT_NEAR(b.x[b.node(0, j)], foil_->te_x + 20.0, 1e-12);
    EXPECT_NEAR(b.x[b.node(b.ni, j)], foil_->te_x + 20.0, 1e-12);
  }
}

TEST(CGrid, OtherAirfoils) {
  for (const char *spec : {"naca2412", "naca4415", "naca64a010"}) {
    const Grid g = make_c_grid(make_airfoil(spec, true, SDEU_DATA_DIR), CGridOptions{});
    expect_valid(g, spec);
  }
  const Grid blunt = make_c_grid(make_airfoil("naca0012", false, SDEU_DATA_DIR), CGridOptions{});
  expect_valid(blunt, "blunt naca0012");
}

TEST(CGrid, Naca64a010ShockBand) {
  CGridOptions o;
  o.band_x0 = 0.35;
  o.band_x1 = 0.65;
  o.band_spacing = 0.008;
  const Grid g = make_c_grid(make_airfoil("naca64a010", true, SDEU_DATA_DIR), o);
  expect_valid(g, "64a010 band");
  const Block &b = g.blocks[0];
  double band_max = 0.0;
  for (int i = c_grid_te_lower(o); i < c_grid_te_upper(o); ++i) {
    const double xm = 0.5 * (b.x[b.node(i, 0)] + b.x[b.node(i + 1, 0)]);
    if (xm > 0.36 && xm < 0.64)
      band_max = std::max(band_max, std::hypot(b.x[b.node(i + 1, 0)] - b.x[b.node(i, 0)], b.y[b.node(i + 1, 0)] - b.y[b.node(i, 0)]));
  }
  EXPECT_LT(band_max, 1.1 * o.band_spacing);
  o.band_spacing = 0.002; // 2 x 150 cells in the band alone: more than the 140 there are
  EXPECT_THROW(make_c_grid(make_airfoil("naca64a010", true, SDEU_DATA_DIR), o), std::runtime_error);
}

TEST(CGrid, SeligFile) {
  const std::string path = write_selig_0012("sdeu_selig_0012.dat");
  const AirfoilGeometry g = make_airfoil(path, true, SDEU_DATA_DIR);
  EXPECT_TRUE(g.sharp_te);
  EXPECT_NEAR(g.te_x, 1.0, 1e-12);
  EXPECT_NEAR(g.te_y, 0.0, 1e-12);
  expect_valid(make_c_grid(g, CGridOptions{}), "selig");
  expect_valid(make_c_grid(make_airfoil(path, false, SDEU_DATA_DIR), CGridOptions{}), "blunt selig");
  std::remove(path.c_str());
}

TEST(CGrid, BadOptionsThrow) {
  const AirfoilGeometry g = make_airfoil("naca0012", true, SDEU_DATA_DIR);
  CGridOptions o;
  o.ni_wake = 0;
  try {
    make_c_grid(g, o);
    FAIL() << "no throw";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("ni_wake 0"), std::string::npos) << e.what();
  }
  o = CGridOptions{};
  o.wall_spacing = -1;
  EXPECT_THROW(make_c_grid(g, o), std::runtime_error);
  o = CGridOptions{};
  o.ni = 44; // 4 surface cells
  EXPECT_THROW(make_c_grid(g, o), std::runtime_error);
}
