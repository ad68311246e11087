// The 3D time domain (real PETSc build) on a one-layer extrusion of a
// parabolic arc, the grid in chords and the same grid scaled by 2.5 and
// shifted: with the same non-dimensional options (k_red = ω c_ref/U∞, pitch
// axis and moment axis in c_ref from the root leading edge, decay radius in
// c_ref) the two runs are the same motion in other units, so the load
// histories agree to the inner tolerance, and the time in grid units scales
// with the grid.
#include <cmath>

#include "grids3d_for_tests.hpp"
#include "petsc_test_main.hpp"
#include "solvers/steady_solver.hpp"
#include "solvers/unsteady_solver.hpp"

using namespace sdeu;

namespace {

FlowProblem<3> problem(double scale, const double shift[3]) {
  Grid grid = test_grids::arc_wing(scale, shift);
  FlowSpec f;
  f.mach = 1.4;
  f.alpha_deg = 1.0;
  f.moment_axis = 0.4;
  return make_flow_problem<3>(std::move(grid), f);
}

UnsteadyOptions options() {
  UnsteadyOptions o;
  o.k_red = 0.5;
  o.amplitude = 0.01 * M_PI / 180.0;
  o.periods = 1;
  o.steps_per_period = 12;
  o.pitch_axis = 0.3;
  o.inner_rtol = 1e-10;
  o.quiet = true;
  return o;
}

} // namespace

TEST(Unsteady3D, SameMotionInOtherUnitsGivesTheSameLoads) {
  const double none[3] = {0.0, 0.0, 0.0}, shift[3] = {3.0, -1.0, 0.5};
  const FlowProblem<3> a = problem(1.0, none), b = problem(2.5, shift);
  std::vector<double> qa = uniform_state<3>(a.conn, a.scheme.q_inf), qb = qa;
  SteadyOptions so;
  so.quiet = true;
  SteadyResult sr;
  ASSERT_EQ(solve_steady<3>(PETSC_COMM_WORLD, a, so, qa, &sr), 0);
  ASSERT_TRUE(sr.converged);
  ASSERT_EQ(solve_steady<3>(PETSC_COMM_WORLD, b, so, qb, &sr), 0);
  ASSERT_TRUE(sr.converged);
  UnsteadyResult ra, rb;
  ASSERT_EQ(solve_unsteady<3>(PETSC_COMM_WORLD, a, qa, options(), &ra), 0);
  ASSERT_EQ(solve_unsteady<3>(PETSC_COMM_WORLD, b, qb, options(), &rb), 0);
  ASSERT_EQ(ra.CL.size(), rb.CL.size());
  double worst = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < ra.CL.size(); ++k) {
    worst = std::max({worst, std::abs(ra.CL[k] - rb.CL[k]), std::abs(ra.CM[k] - rb.CM[k])});
    scale = std::max(scale, std::abs(ra.CL[k] - ra.CL[0]));
    EXPECT_NEAR(rb.t[k], 2.5 * ra.t[k], 1e-12 * (1 + rb.t[k])); // time in grid units / a∞
  }
  std::printf("  C_L history: largest difference %.2e (excursion %.2e); CL1 (%.6f, %.6f) / (%.6f, %.6f)\n", worst, scale,
              ra.CL1.real(), ra.CL1.imag(), rb.CL1.real(), rb.CL1.imag());
  EXPECT_GT(scale, 1e-5); // the loads do move
  EXPECT_LT(worst, 1e-6 * scale); // measured 2e-15 of 6e-4: the same Newton path in other units
}
