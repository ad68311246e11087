// The reference geometry and the 3D modes in the frequency domain (complex
// PETSc build), on a one-layer 3D extrusion of a parabolic arc:
//  * coefficients and first harmonics do not depend on the grid's length
//    unit or origin: the same case on the grid scaled by 2.5 and shifted
//    gives the same steady C_L, C_D, C_M and the same lfd pitch and plunge
//    C̃_L, C̃_M at the same k_red (ω = k U∞/c_ref scales with the grid);
//  * a `file:` mode that samples the rigid pitch field at scattered points
//    (not the wall nodes) gives the loads of the built-in pitch: the spline's
//    affine part carries a linear field exactly, so they agree to the
//    solver's accuracy.
#include <cmath>
#include <cstdio>
#include <random>

#include "grids3d_for_tests.hpp"
#include "petsc_test_main.hpp"
#include "solvers/lfd_solver.hpp"
#include "solvers/steady_solver.hpp"

using namespace sdeu;

namespace {

struct Case {
  FlowProblem<3> p;
  std::vector<double> q;
  Loads<double> L;
};

Case solve_case(double scale, const double shift[3]) {
  FlowSpec f;
  f.mach = 1.4;
  f.alpha_deg = 1.0;
  f.moment_axis = 0.4;
  Case c;
  c.p = make_flow_problem<3>(test_grids::arc_wing(scale, shift), f);
  c.q = uniform_state<3>(c.p.conn, c.p.scheme.q_inf);
  SteadyOptions o;
  o.quiet = true;
  SteadyResult r;
  EXPECT_EQ(solve_steady<3>(PETSC_COMM_WORLD, c.p, o, c.q, &r), 0);
  EXPECT_TRUE(r.converged) << r.reason;
  c.L = integrate_loads<3, double>(c.p.conn, c.p.scheme, c.p.geom, c.p.X.data(), c.q.data(), c.p.axes);
  return c;
}

std::vector<LfdEntry> run(const Case &c, LfdOptions o) {
  o.quiet = true;
  o.solver.rtol = 1e-11;
  std::vector<LfdEntry> out;
  LfdSummary s;
  EXPECT_EQ(solve_lfd<3>(PETSC_COMM_WORLD, c.p, c.q, o, false, &out, &s), 0);
  return out;
}

double rel(cplx a, cplx b) { return std::abs(a - b) / std::abs(b); }

} // namespace

TEST(ReferenceGeometry, CoefficientsDoNotDependOnTheGridUnitOrOrigin) {
  const double none[3] = {0.0, 0.0, 0.0}, shift[3] = {3.0, -1.0, 0.5}, s = 2.5;
  const Case a = solve_case(1.0, none), b = solve_case(s, shift);
  // the defaults from the grid: root chord, half-wing planform, root leading edge
  EXPECT_NEAR(a.p.ref.chord, 1.0, 1e-12);
  EXPECT_NEAR(a.p.ref.area, 0.6, 1e-3); // chord × depth, to the projection of the thin arc
  EXPECT_NEAR(b.p.ref.chord, s * a.p.ref.chord, 1e-12);
  EXPECT_NEAR(b.p.ref.area, s * s * a.p.ref.area, 1e-10);
  EXPECT_NEAR(b.p.ref.x_le, s * a.p.ref.x_le + shift[0], 1e-12);
  EXPECT_NEAR(b.p.ref.z_le, s * a.p.ref.z_le + shift[2], 1e-12);
  EXPECT_NEAR(b.p.axes.moment_axis, s * a.p.axes.moment_axis + shift[0], 1e-12);
  std::printf("  steady CL %.10f / %.10f, CD %.10f / %.10f, CM %.10f / %.10f\n", a.L.CL, b.L.CL, a.L.CD, b.L.CD,
              a.L.CM, b.L.CM);
  EXPECT_GT(std::abs(a.L.CL), 0.02);
  EXPECT_NEAR(b.L.CL, a.L.CL, 1e-8 * std::abs(a.L.CL));
  EXPECT_NEAR(b.L.CD, a.L.CD, 1e-8 * std::abs(a.L.CD));
  EXPECT_NEAR(b.L.CM, a.L.CM, 1e-8 * std::abs(a.L.CM));
  LfdOptions o;
  o.k_red = {0.3};
  o.modes = {"pitch", "plunge"};
  o.pitch_axis = 0.3;
  const auto ra = run(a, o), rb = run(b, o);
  ASSERT_EQ(ra.size(), 2u);
  ASSERT_EQ(rb.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    std::printf("  %s: CL (%.8f, %.8f) / (%.8f, %.8f), CM (%.8f, %.8f) / (%.8f, %.8f)\n", ra[j].mode.c_str(),
                ra[j].CL.real(), ra[j].CL.imag(), rb[j].CL.real(), rb[j].CL.imag(), ra[j].CM.real(), ra[j].CM.imag(),
                rb[j].CM.real(), rb[j].CM.imag());
    EXPECT_LT(rel(rb[j].CL, ra[j].CL), 1e-7) << ra[j].mode;
    EXPECT_LT(rel(rb[j].CM, ra[j].CM), 1e-7) << ra[j].mode;
    for (std::size_t i = 0; i < 2; ++i)
      EXPECT_LT(rel(rb[j].generalized_force[i], ra[j].generalized_force[i]), 1e-7) << ra[j].mode << " Q" << i;
  }
}

TEST(FileModes, ScatteredSamplesOfPitchGiveThePitchLoads) {
  const double shift[3] = {0.7, 0.2, -0.3};
  const Case c = solve_case(1.3, shift);
  const MotionMode pitch = parse_mode("pitch", c.p.ref, 0.25, 0.75);
  // 80 random points in a box around the section (none on the wall)
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::string path = ::testing::TempDir() + "pitch_scattered.mode";
  FILE *f = std::fopen(path.c_str(), "w");
  const double c_ref = c.p.ref.chord, span = c.p.ref.area / c_ref;
  for (int k = 0; k < 80; ++k) {
    const double p[3] = {c.p.ref.x_le + c_ref * (1.2 * u(rng) - 0.1), shift[1] - span * u(rng),
                         c.p.ref.z_le + c_ref * 0.1 * (u(rng) - 0.5)};
    double d[3];
    mode_displacement(pitch, 3, p, d);
    std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g\n", p[0], p[1], p[2], d[0], d[1], d[2]);
  }
  std::fclose(f);
  LfdOptions o;
  o.k_red = {0.2};
  o.pitch_axis = 0.25; // = the moment axis below: the built-in pitch's reference point does not move either
  o.modes = {"pitch", "file:" + path};
  Case m = c;
  m.p.flow.moment_axis = 0.25;
  m.p.axes = load_axes(m.p.flow, m.p.ref);
  const auto r = run(m, o);
  ASSERT_EQ(r.size(), 2u);
  std::printf("  pitch CL (%.10f, %.10f) CM (%.10f, %.10f); file CL (%.10f, %.10f) CM (%.10f, %.10f)\n",
              r[0].CL.real(), r[0].CL.imag(), r[0].CM.real(), r[0].CM.imag(), r[1].CL.real(), r[1].CL.imag(),
              r[1].CM.real(), r[1].CM.imag());
  EXPECT_LT(rel(r[1].CL, r[0].CL), 1e-8);
  EXPECT_LT(rel(r[1].CM, r[0].CM), 1e-8);
  EXPECT_LT(std::abs(r[1].CD - r[0].CD), 1e-8 * std::abs(r[0].CL));
}
