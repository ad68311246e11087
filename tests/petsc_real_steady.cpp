// The steady Newton–Krylov solver: the Jacobian assembly straight into the
// BAIJ values against MatSetValuesBlocked, convergence to round-off with the
// quadratic rate of an exact Jacobian, the lift slope of the parabolic arc
// at Mach 1.4 against linear supersonic theory, direct factorizations giving
// the same state as GMRES + ILU, and a real-arithmetic build.
#include <cmath>

#include "jacobian/jacobian_assembly.hpp"
#include "mesh/grid_factory.hpp"
#include "petsc_test_main.hpp"
#include "solvers/steady_solver.hpp"

using namespace sdeu;

namespace {

struct SteadyCase {
  FlowProblem<2> p;
  std::vector<double> q;
  SteadyResult res;
  Loads<double> loads;
};

SteadyCase solve(const GridSpec &gs, double mach, double alpha) {
  SteadyCase c;
  FlowSpec f;
  f.mach = mach;
  f.alpha_deg = alpha;
  f.moment_axis = 0.5;
  c.p = make_flow_problem<2>(make_grid(gs), f);
  c.q = uniform_state<2>(c.p.conn, c.p.scheme.q_inf);
  SteadyOptions o;
  o.quiet = true;
  EXPECT_EQ(solve_steady<2>(PETSC_COMM_WORLD, c.p, o, c.q, &c.res), 0);
  c.loads = integrate_loads<2, double>(c.p.conn, c.p.scheme, c.p.geom, c.p.X.data(), c.q.data(), c.p.axes);
  return c;
}

GridSpec parabolic_grid() {
  GridSpec g;
  g.airfoil = "parabolic:0.03";
  return g;
}

} // namespace

TEST(Build, RealArithmetic) {
  static_assert(sizeof(PetscScalar) == sizeof(double), "the steady solver links the real PETSc");
}

// Newton with the exact Jacobian converges quadratically: once in the
// Newton regime, ‖R_{n+1}‖ ≤ K ‖R_n‖² with one K for the last steps.
TEST(Steady, ParabolicArcConvergesQuadratically) {
  const SteadyCase c = solve(parabolic_grid(), 1.4, 2.0);
  ASSERT_TRUE(c.res.converged) << c.res.reason;
  EXPECT_LE(c.res.iterations, 30);
  const auto &h = c.res.history;
  ASSERT_GE(h.size(), 4u);
  // the last three steps above the round-off floor
  std::vector<double> r;
  for (const auto &it : h)
    if (it.residual > 100 * c.res.round_off_floor) r.push_back(it.residual);
  ASSERT_GE(r.size(), 3u);
  const std::size_t n = r.size();
  const double K1 = r[n - 2] / (r[n - 3] * r[n - 3]), K2 = r[n - 1] / (r[n - 2] * r[n - 2]);
  std::printf("  last residuals %.3e %.3e %.3e, K = %.3g, %.3g\n", r[n - 3], r[n - 2], r[n - 1], K1, K2);
  EXPECT_LT(r[n - 1] / r[n - 2], 1e-2); // superlinear
  EXPECT_LT(K2, 10 * K1);               // quadratic: the same constant
}

// Linear supersonic theory: c_L = 4α/√(M²−1). Thickness and the shock
// capturing change it little at τ = 3 %: within 3 %.
TEST(Steady, ParabolicArcLiftSlopeAgainstLinearTheory) {
  const SteadyCase c = solve(parabolic_grid(), 1.4, 2.0);
  const double theory = 4.0 * (2.0 * M_PI / 180.0) / std::sqrt(1.4 * 1.4 - 1.0);
  std::printf("  CL = %.5f, linear theory %.5f (%.2f %%)\n", c.loads.CL, theory, 100 * (c.loads.CL / theory - 1));
  EXPECT_NEAR(c.loads.CL / theory, 1.0, 0.03);
  // wave drag of linear theory: 4α²/β + (16/3)τ²/β for the parabolic arc
  const double beta = std::sqrt(1.4 * 1.4 - 1.0), a = 2.0 * M_PI / 180.0;
  const double cd = (4 * a * a + 16.0 / 3.0 * 0.03 * 0.03) / beta;
  std::printf("  CD = %.5f, linear theory %.5f\n", c.loads.CD, cd);
  EXPECT_NEAR(c.loads.CD / cd, 1.0, 0.05);
}

TEST(Steady, DirectSolversGiveTheSameState) {
  GridSpec g = parabolic_grid();
  g.ni = 60;
  g.ni_airfoil = 30;
  g.nj = 16;
  const SteadyCase ref = solve(g, 1.4, 1.0);
  for (const char *pkg : {"umfpack", "mumps", "petsc"}) {
    PetscOptionsSetValue(nullptr, "-steady_pc_type", "lu");
    PetscOptionsSetValue(nullptr, "-steady_pc_factor_mat_solver_type", pkg);
    const SteadyCase c = solve(g, 1.4, 1.0);
    PetscOptionsClearValue(nullptr, "-steady_pc_type");
    PetscOptionsClearValue(nullptr, "-steady_pc_factor_mat_solver_type");
    ASSERT_TRUE(c.res.converged) << pkg;
    double d = 0.0, s = 0.0;
    for (std::size_t i = 0; i < c.q.size(); ++i) d = std::max(d, std::abs(c.q[i] - ref.q[i])), s = std::max(s, std::abs(ref.q[i]));
    EXPECT_LT(d / s, 1e-10) << pkg;
    EXPECT_NEAR(c.loads.CL, ref.loads.CL, 1e-10) << pkg;
  }
}

// Every assembly after the first writes straight into the BAIJ values
// (jacobian_assembly.cpp); the first goes through MatSetValuesBlocked. Both
// give the same matrix, bit for bit, for the MUSCL Jacobian and for the
// first-order one (whose structure, set by its first assembly, is the
// compact stencil), with the pseudo-time diagonal.
TEST(Assembly, StraightIntoBaijEqualsMatSetValuesBlocked) {
  FlowSpec f;
  f.mach = 0.8;
  f.alpha_deg = 1.25;
  GridSpec gs = parabolic_grid();
  FlowProblem<2> p = make_flow_problem<2>(make_grid(gs), f);
  std::vector<double> q = uniform_state<2>(p.conn, p.scheme.q_inf), q2 = q;
  for (std::size_t i = 0; i < q.size(); ++i) q[i] *= 1.0 + 0.02 * std::sin(0.37 * i), q2[i] *= 1.0 + 0.01 * std::cos(0.11 * i);
  std::vector<PetscScalar> diag(p.conn.cells);
  for (std::size_t c = 0; c < diag.size(); ++c) diag[c] = 0.1 + 0.01 * (c % 7);
  for (bool first_order : {false, true}) {
    Scheme<2> s = p.scheme;
    if (first_order) s.muscl.order = Reconstruction::FirstOrder;
    Mat A, B;
    PetscCallVoid(create_flow_matrix(PETSC_COMM_WORLD, p.conn, 4, "test_", &A, MATBAIJ));
    PetscCallVoid(create_flow_matrix(PETSC_COMM_WORLD, p.conn, 4, "test_", &B, MATBAIJ));
    PetscCallVoid(assemble_flow_jacobian<2>(p.conn, s, p.geom, q.data(), diag.data(), A));   // general path
    PetscCallVoid(assemble_flow_jacobian<2>(p.conn, s, p.geom, q2.data(), nullptr, B));     // general path
    PetscCallVoid(assemble_flow_jacobian<2>(p.conn, s, p.geom, q.data(), diag.data(), B));  // straight in
    PetscReal norm_a = 0.0, norm_d = 1.0;
    PetscCallVoid(MatNorm(A, NORM_FROBENIUS, &norm_a));
    PetscCallVoid(MatAXPY(B, -1.0, A, SAME_NONZERO_PATTERN));
    PetscCallVoid(MatNorm(B, NORM_FROBENIUS, &norm_d));
    EXPECT_GT(norm_a, 1.0);
    EXPECT_EQ(norm_d, 0.0) << (first_order ? "first order" : "MUSCL");
    PetscCallVoid(MatDestroy(&A));
    PetscCallVoid(MatDestroy(&B));
  }
}
