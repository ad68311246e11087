// The reference geometry from the grid (mesh/reference_geometry.hpp) and the
// load coefficients on it: the defaults (root chord, half-wing planform, root
// leading edge) on a one-layer wing, the options overriding them, 2D left as
// it was (c = 1), and C_L, C_D, C_M of any flow state unchanged by a uniform
// scaling and translation of the grid.
#include <gtest/gtest.h>

#include <random>

#include "grids3d_for_tests.hpp"
#include "solvers/flow_problem.hpp"

using namespace sdeu;

namespace {

Grid section_grid(int dim, double scale = 1.0, const double *shift = nullptr) {
  GridSpec g;
  g.ni = 60;
  g.ni_wake = 10;
  g.nj = 8;
  if (dim == 3) g.extrude = 0.5;
  Grid grid = make_grid(g);
  const double none[3] = {0.0, 0.0, 0.0};
  test_grids::scale_and_shift(grid, scale, shift ? shift : none);
  return grid;
}

} // namespace

TEST(ReferenceGeometry, DefaultsFromTheWallAndOptions) {
  FlowSpec f;
  const FlowProblem<3> p = make_flow_problem<3>(section_grid(3), f);
  // the sharp-trailing-edge NACA 0012 closes at x = 1.0089304 (airfoil.hpp)
  EXPECT_NEAR(p.ref.chord, 1.0089304, 1e-6);
  EXPECT_NEAR(p.ref.x_le, 0.0, 1e-12);
  EXPECT_NEAR(p.ref.z_le, 0.0, 1e-12);
  EXPECT_NEAR(p.ref.area, 0.5 * p.ref.chord, 1e-9); // depth 0.5 × chord: both skins project it
  EXPECT_NEAR(p.axes.moment_axis, 0.25 * p.ref.chord, 1e-12);
  f.ref_chord = 2.0;
  f.ref_area = 3.0;
  const FlowProblem<3> q = make_flow_problem<3>(section_grid(3), f);
  EXPECT_EQ(q.ref.chord, 2.0);
  EXPECT_EQ(q.ref.area, 3.0);
  EXPECT_NEAR(q.axes.moment_axis, 0.5, 1e-12);
  // 2D: the unit chord as before, whatever the wall's extent
  const FlowProblem<2> r = make_flow_problem<2>(section_grid(2), FlowSpec{});
  EXPECT_EQ(r.ref.chord, 1.0);
  EXPECT_EQ(r.ref.area, 1.0);
  EXPECT_EQ(r.axes.moment_axis, 0.25);
  EXPECT_EQ(r.axes.reference_up, 0.0);
}

TEST(ReferenceGeometry, CoefficientsInvariantToScaleAndOrigin) {
  FlowSpec f;
  f.mach = 0.7;
  f.alpha_deg = 2.0;
  f.moment_axis = 0.4;
  const double shift[3] = {-2.0, 0.7, 1.1}, s = 3.7;
  const FlowProblem<3> a = make_flow_problem<3>(section_grid(3), f), b = make_flow_problem<3>(section_grid(3, s, shift), f);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> q(a.conn.cells * 5);
  for (std::size_t i = 0; i < a.conn.cells; ++i)
    for (int m = 0; m < 5; ++m) q[5 * i + m] = a.scheme.q_inf[m] * (1 + 0.05 * u(rng)) + (m > 0 && m < 4 ? 0.05 * u(rng) : 0.0);
  const auto La = integrate_loads<3, double>(a.conn, a.scheme, a.geom, a.X.data(), q.data(), a.axes);
  const auto Lb = integrate_loads<3, double>(b.conn, b.scheme, b.geom, b.X.data(), q.data(), b.axes);
  std::printf("  CL %.15f / %.15f, CD %.15f / %.15f, CM %.15f / %.15f\n", La.CL, Lb.CL, La.CD, Lb.CD, La.CM, Lb.CM);
  EXPECT_GT(std::abs(La.CM), 1e-3);
  EXPECT_NEAR(Lb.CL, La.CL, 1e-12 * (1 + std::abs(La.CL)));
  EXPECT_NEAR(Lb.CD, La.CD, 1e-12 * (1 + std::abs(La.CD)));
  EXPECT_NEAR(Lb.CM, La.CM, 1e-12 * (1 + std::abs(La.CM)));
  // the scheme's limiter scale is in c_ref units too
  for (std::size_t fi = 0; fi < a.conn.faces.size(); ++fi)
    for (int m = 0; m < 5; ++m)
      ASSERT_NEAR(b.scheme.limiter_eps[fi][m], a.scheme.limiter_eps[fi][m], 1e-12 * a.scheme.limiter_eps[fi][m]);
}
