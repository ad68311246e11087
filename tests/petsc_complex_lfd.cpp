// The frequency-domain solve, in the complex PETSc build: that it really
// computes in complex arithmetic; the true residual of its solutions checked
// independently of PETSc (matrix-free AD Jacobian); linearity in the mode
// amplitude; independence of the grid-deformation choice; the quasi-steady
// plunge-rate / pitch equivalence; the rigid transfer of the moment between
// axes; the generalized forces of pitch and plunge as moment and lift; no
// first-harmonic drag on a symmetric airfoil at zero mean incidence; and the
// sweep's preconditioner reuse giving the same answers.
#include <cmath>

#include "jacobian/flux_jacobian.hpp"
#include "jacobian/jacobian_assembly.hpp"
#include "jacobian/motion_sensitivity.hpp"
#include "jacobian/shifted_operator.hpp"
#include "mesh/grid_factory.hpp"
#include "petsc_test_main.hpp"
#include "solvers/lfd_laplace.hpp"
#include "solvers/lfd_solver.hpp"
#include "solvers/steady_solver.hpp"

using namespace sdeu;

namespace {

// The mean flow comes from a few Newton steps of the same solver code
// compiled for complex PETSc (the real program does this in production).
struct Case {
  FlowProblem<2> p;
  std::vector<double> q;
};

Case parabolic_case(double moment_axis = 0.5) {
  GridSpec g;
  g.airfoil = "parabolic:0.03";
  g.ni = 60;
  g.ni_airfoil = 30;
  g.nj = 16;
  FlowSpec f;
  f.mach = 1.4;
  f.moment_axis = moment_axis;
  Case c;
  c.p = make_flow_problem<2>(make_grid(g), f);
  c.q = uniform_state<2>(c.p.conn, c.p.scheme.q_inf);
  SteadyOptions o;
  o.quiet = true;
  SteadyResult r;
  EXPECT_EQ(solve_steady<2>(PETSC_COMM_WORLD, c.p, o, c.q, &r), 0);
  EXPECT_TRUE(r.converged) << r.reason << " after " << r.iterations << " steps, |R|/|R0| " << r.r / r.r0;
  return c;
}

std::vector<LfdEntry> run(const Case &c, LfdOptions o, bool keep = false) {
  o.quiet = true;
  std::vector<LfdEntry> out;
  LfdSummary s;
  EXPECT_EQ(solve_lfd<2>(PETSC_COMM_WORLD, c.p, c.q, o, keep, &out, &s), 0);
  return out;
}

double rel(cplx a, cplx b) { return std::abs(a - b) / std::abs(b); }

// The checks below compare at 1e-8 .. 1e-9: solve far below that.
LfdOptions tight_options() {
  LfdOptions o;
  o.solver.rtol = 1e-11;
  return o;
}

} // namespace

TEST(Build, ComplexArithmetic) {
  static_assert(sizeof(PetscScalar) == 2 * sizeof(double), "lfd links the complex PETSc");
  const PetscScalar i = PETSC_i;
  EXPECT_EQ(PetscRealPart(i * i), -1.0);
  Vec v;
  PetscScalar dot;
  ASSERT_EQ(VecCreateSeq(PETSC_COMM_SELF, 3, &v), 0);
  VecSet(v, PetscScalar(1.0, 1.0));
  VecDot(v, v, &dot); // Σ v conj(v) = 3·|1+i|² = 6
  EXPECT_NEAR(PetscRealPart(dot), 6.0, 1e-14);
  EXPECT_NEAR(PetscImaginaryPart(dot), 0.0, 1e-14);
  VecDestroy(&v);
}

// The Krylov operator (real blocks, complex vectors) against the assembled
// complex PETSc matrix J + iσV that the preconditioner factors.
TEST(Lfd, RealOperatorMatchesTheAssembledComplexMatrix) {
  const Case c = parabolic_case();
  BlockCsr J = flow_matrix_pattern(c.p.conn, 4);
  assemble_flow_jacobian<2>(c.p.conn, c.p.scheme, c.p.geom, c.q.data(), J);
  const double sigma = 0.83;
  std::vector<PetscScalar> diag;
  for (double V : c.p.geom.volume) diag.push_back(PetscScalar(0.0, sigma * V));
  Mat A;
  ASSERT_EQ(flow_matrix_from_csr(PETSC_COMM_WORLD, J, diag.data(), "test_", &A), 0);
  ShiftedOperator op;
  ASSERT_EQ(op.setup(PETSC_COMM_WORLD, J, c.p.geom.volume), 0);
  op.set_frequency(sigma);
  Vec x, y, z;
  MatCreateVecs(A, &x, &y);
  VecDuplicate(y, &z);
  PetscScalar *xx;
  VecGetArray(x, &xx);
  PetscInt n;
  VecGetLocalSize(x, &n);
  for (PetscInt i = 0; i < n; ++i) xx[i] = PetscScalar(std::sin(0.37 * i), std::cos(1.3 * i));
  VecRestoreArray(x, &xx);
  for (Mat shell : {op.shifted(), op.jacobian()}) {
    MatMult(shell, x, y);
    if (shell == op.jacobian()) { // J x = A x − iσV x
      Vec w;
      VecDuplicate(x, &w);
      for (PetscInt i = 0; i < n; ++i) VecSetValue(w, i, -diag[i / 4], INSERT_VALUES);
      VecAssemblyBegin(w);
      VecAssemblyEnd(w);
      VecPointwiseMult(w, w, x);
      MatMult(A, x, z);
      VecAXPY(z, 1.0, w);
      VecDestroy(&w);
    } else {
      MatMult(A, x, z);
    }
    PetscReal nz, nd;
    VecNorm(z, NORM_2, &nz);
    VecAXPY(z, -1.0, y);
    VecNorm(z, NORM_2, &nd);
    EXPECT_LT(nd / nz, 1e-14);
  }
  VecDestroy(&x);
  VecDestroy(&y);
  VecDestroy(&z);
  MatDestroy(&A);
}

TEST(Lfd, SolutionSatisfiesTheSystem) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.7};
  o.modes = {"pitch"};
  o.pitch_axis = 0.5;
  const auto r = run(c, o, true);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_LT(r[0].true_residual, 1e-9);
  // independent check: (∂R/∂q + iωV) q̃ + b by AD, not with the PETSc matrix
  const double omega = 0.7 * 1.4;
  const MotionMode m = parse_mode("pitch", 0.5, 0.75);
  const auto dX = grid_perturbation(c.p.conn, c.p.X, m, DeformationOptions{});
  const MotionSource S = motion_source<2>(c.p.conn, c.p.scheme, c.p.X, c.q, dX);
  std::vector<double> re(c.q.size()), im(c.q.size());
  for (std::size_t i = 0; i < re.size(); ++i) re[i] = r[0].field[i].real(), im[i] = r[0].field[i].imag();
  const auto Jre = jacobian_times<2>(c.p.conn, c.p.scheme, c.p.geom, c.q.data(), re.data());
  const auto Jim = jacobian_times<2>(c.p.conn, c.p.scheme, c.p.geom, c.q.data(), im.data());
  double num = 0, den = 0;
  for (std::size_t i = 0; i < re.size(); ++i) {
    const double V = c.p.geom.volume[i / 4];
    const cplx Aq(Jre[i] - omega * V * im[i], Jim[i] + omega * V * re[i]);
    const cplx b = -cplx(S.dR_dx[i], omega * (S.dR_dxdot[i] + S.dV_q[i]));
    num += std::norm(Aq - b);
    den += std::norm(b);
  }
  EXPECT_LT(std::sqrt(num / den), 1e-9);
}

TEST(Lfd, ZeroFrequencyIsRealAndQuasiSteadyPlungeMatchesPitch) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.0, 1e-3};
  o.modes = {"pitch", "plunge"};
  o.pitch_axis = 0.5;
  o.deformation.kind = Deformation::Rigid; // a plunged grid is the same grid: C̃_L,h(0) = 0 exactly
  const auto r = run(c, o);
  EXPECT_LT(std::abs(r[1].CL), 1e-9);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_LT(std::abs(r[0].CL.imag()), 1e-9 * std::abs(r[0].CL));
  // plunge h (up) at rate ḣ is an incidence −ḣ/U: C̃_L,h = −i k C_L,α to O(k²)
  const cplx expected = cplx(0.0, -1e-3) * r[0].CL;
  EXPECT_LT(rel(r[3].CL, expected), 2e-3) << r[3].CL << " vs " << expected;
  // supersonic linear theory: C_L,α = 4/√(M²−1) (thickness 3 %: within 3 %)
  EXPECT_NEAR(r[0].CL.real() / (4.0 / std::sqrt(1.4 * 1.4 - 1.0)), 1.0, 0.03);
}

TEST(Lfd, LinearInTheModeAmplitudeAndIndependentOfTheDeformation) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.5};
  o.modes = {"pitch"};
  o.pitch_axis = 0.5;
  const auto blend = run(c, o);
  o.deformation.kind = Deformation::Rigid;
  const auto rigid = run(c, o);
  o.deformation.kind = Deformation::Blend;
  o.deformation.decay_radius = 2.0; // a much stiffer blend
  const auto tight = run(c, o);
  EXPECT_LT(rel(rigid[0].CL, blend[0].CL), 5e-3);
  EXPECT_LT(rel(rigid[0].CM, blend[0].CM), 5e-3);
  EXPECT_LT(rel(tight[0].CL, blend[0].CL), 5e-3);
  // linearity: a mode file with twice the pitch displacement gives twice the loads
  const MotionMode m = parse_mode("pitch", 0.5, 0.75);
  const std::string path = ::testing::TempDir() + "pitch_x2.mode";
  FILE *f = std::fopen(path.c_str(), "w");
  for (int n : wall_nodes(c.p.conn)) {
    double d[3];
    mode_displacement(m, 2, &c.p.X[3 * n], d);
    std::fprintf(f, "%.17g %.17g %.17g %.17g\n", c.p.X[3 * n], c.p.X[3 * n + 1], 2 * d[0], 2 * d[1]);
  }
  std::fclose(f);
  o.deformation = DeformationOptions{};
  o.modes = {"file:" + path};
  const auto twice = run(c, o);
  EXPECT_LT(rel(twice[0].CL, 2.0 * blend[0].CL), 1e-9);
  EXPECT_LT(rel(twice[0].CM, 2.0 * blend[0].CM), 1e-9);
}

// CM̃_b = CM̃_a + (x_b − x_a)(C̃_L + C̄_D) at α₀ = 0 for a body-fixed moment
// axis in pitch (the axis moves by ỹ = −(x − x_p) and sees the mean drag).
TEST(Lfd, MomentTransferBetweenAxes) {
  const Case a = parabolic_case(0.25), b = parabolic_case(0.6);
  LfdOptions o = tight_options();
  o.k_red = {0.0, 0.8};
  o.modes = {"pitch"};
  o.pitch_axis = 0.4;
  const auto ra = run(a, o), rb = run(b, o);
  const double CD = integrate_loads<2, double>(a.p.conn, a.p.scheme, a.p.geom, a.p.X.data(), a.q.data(), a.p.axes).CD;
  for (std::size_t k = 0; k < ra.size(); ++k) {
    const cplx expected = ra[k].CM + (0.6 - 0.25) * (ra[k].CL + CD);
    EXPECT_LT(std::abs(rb[k].CM - expected), 1e-9 * std::abs(ra[k].CL)) << "k " << ra[k].k_red;
    EXPECT_LT(rel(rb[k].CL, ra[k].CL), 1e-12);
  }
}

// The generalized forces of the solver's sweep (mesh/mode_kinematics.hpp):
// with the pitch axis at the moment axis, Q_pitch,j is the moment and
// Q_plunge,j the lift (α₀ = 0), in phase and in quadrature, every k.
TEST(Lfd, GeneralizedForcesAreTheMomentAndTheLift) {
  const Case c = parabolic_case(0.4);
  LfdOptions o = tight_options();
  o.k_red = {0.0, 0.6};
  o.modes = {"pitch", "plunge"};
  o.pitch_axis = 0.4;
  const auto r = run(c, o);
  ASSERT_EQ(r.size(), 4u);
  for (const auto &e : r) {
    ASSERT_EQ(e.generalized_force.size(), 2u);
    EXPECT_LT(std::abs(e.generalized_force[0] - e.CM), 1e-10 * (1 + std::abs(e.CM))) << e.mode << " k " << e.k_red;
    EXPECT_LT(std::abs(e.generalized_force[1] - e.CL), 1e-10 * (1 + std::abs(e.CL))) << e.mode << " k " << e.k_red;
  }
}

// Drag is even in the incidence: its first harmonic vanishes for a symmetric
// airfoil oscillating about α₀ = 0 (the mean flow carries no asymmetry).
TEST(Lfd, SymmetricAirfoilHasNoFirstHarmonicDrag) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.3};
  o.modes = {"pitch", "plunge"};
  const auto r = run(c, o);
  for (const auto &e : r) EXPECT_LT(std::abs(e.CD), 1e-6 * std::abs(e.CL)) << e.mode;
}

TEST(Lfd, PreconditionerReusePoliciesAgree) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.2, 0.4, 0.6};
  o.modes = {"pitch", "plunge"};
  std::vector<std::vector<LfdEntry>> all;
  for (ReusePolicy pol : {ReusePolicy::None, ReusePolicy::Frequency, ReusePolicy::Sweep}) {
    o.solver.policy = pol;
    all.push_back(run(c, o));
  }
  int built_none = 0, built_freq = 0, built_sweep = 0;
  for (std::size_t k = 0; k < all[0].size(); ++k) {
    built_none += all[0][k].preconditioner_built;
    built_freq += all[1][k].preconditioner_built;
    built_sweep += all[2][k].preconditioner_built;
    for (int p = 1; p < 3; ++p) {
      EXPECT_LT(rel(all[p][k].CL, all[0][k].CL), 1e-8);
      EXPECT_LT(rel(all[p][k].CM, all[0][k].CM), 1e-8);
    }
  }
  EXPECT_EQ(built_none, 6);
  EXPECT_EQ(built_freq, 3);
  EXPECT_LE(built_sweep, built_freq);

  // a reused preconditioner allowed only 3 iterations: rebuilt at the new
  // frequency, the solve continues from where it stopped, same answers
  o.solver.policy = ReusePolicy::Sweep;
  o.solver.rebuild_iterations = 3;
  const auto capped = run(c, o);
  int built_capped = 0;
  for (std::size_t k = 0; k < capped.size(); ++k) {
    built_capped += capped[k].preconditioner_built;
    EXPECT_LT(rel(capped[k].CL, all[0][k].CL), 1e-8);
    EXPECT_LT(capped[k].true_residual, 10 * o.solver.rtol);
  }
  EXPECT_EQ(built_capped, 3); // every new frequency needed its own
}

TEST(Lfd, InitialGuessFromEarlierSolutions) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.2, 0.3, 0.3};
  o.modes = {"pitch", "plunge"};
  o.solver.guess_basis = 0;
  const auto cold = run(c, o);
  o.solver.guess_basis = 10;
  const auto warm = run(c, o);
  ASSERT_EQ(warm.size(), 6u);
  // only the start changes: the same solutions to the solve tolerance
  for (std::size_t k = 0; k < warm.size(); ++k) {
    EXPECT_LT(rel(warm[k].CL, cold[k].CL), 1e-8);
    EXPECT_LT(rel(warm[k].CM, cold[k].CM), 1e-8);
    EXPECT_EQ(cold[k].guess_residual, 1.0);
  }
  EXPECT_EQ(warm[0].guess_residual, 1.0); // nothing stored yet
  // a frequency solved already: the minimal-residual combination of the
  // stored solutions is that solution (A(ω) X y built from J X and V X)
  EXPECT_LT(warm[4].guess_residual, 1e-9);
  EXPECT_LT(warm[5].guess_residual, 1e-9);
  EXPECT_LE(warm[4].linear_iterations, 1);
  // a new frequency: the combination is a real improvement on zero
  EXPECT_LT(warm[2].guess_residual, 0.5);
}

// sdeu's block ILU (the default preconditioner) against PETSc's ILU of the
// assembled complex matrix, same fill level and RCM ordering: with factors in
// double precision the two are the same preconditioner, so the Krylov
// iterations match (up to round-off in the last one) and so do the answers;
// with single-precision or bfloat16 factors the iterations differ a little.
// With two modes stacked (-lfd_stack_modes, one Krylov iteration for both):
// the same answers, each mode to its own tolerance, in about as many
// iterations as the harder mode alone.
TEST(Lfd, BlockIluIsPetscIlu) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.3, 1.2};
  o.solver.policy = ReusePolicy::Frequency;
  PetscOptionsSetValue(nullptr, "-lfd_pc_factor_levels", "1");
  PetscOptionsSetValue(nullptr, "-lfd_pc_factor_mat_ordering_type", "rcm");
  auto runs = [&](bool petsc, IluStorage storage, std::vector<std::string> modes) {
    o.modes = modes;
    o.solver.bilu_storage = storage;
    o.solver.stack_modes = modes.size() > 1 && !petsc;
    if (petsc) PetscOptionsSetValue(nullptr, "-lfd_pc_type", "ilu");
    const auto r = run(c, o);
    PetscOptionsClearValue(nullptr, "-lfd_pc_type");
    return r;
  };
  const auto ours = runs(false, IluStorage::Double, {"pitch"}), single = runs(false, IluStorage::Single, {"pitch"});
  const auto half = runs(false, IluStorage::Half, {"pitch"});
  const auto petsc = runs(true, IluStorage::Double, {"pitch"});
  const auto stacked = runs(false, IluStorage::Single, {"pitch", "plunge"});
  const auto one_by_one = runs(true, IluStorage::Double, {"pitch", "plunge"});
  PetscOptionsClearValue(nullptr, "-lfd_pc_factor_levels");
  PetscOptionsClearValue(nullptr, "-lfd_pc_factor_mat_ordering_type");
  ASSERT_EQ(ours.size(), 2u);
  ASSERT_EQ(petsc.size(), 2u);
  for (std::size_t k = 0; k < ours.size(); ++k) {
    EXPECT_NEAR(ours[k].linear_iterations, petsc[k].linear_iterations, 1) << "solve " << k;
    EXPECT_NEAR(single[k].linear_iterations, petsc[k].linear_iterations, 3) << "solve " << k;
    EXPECT_NEAR(half[k].linear_iterations, petsc[k].linear_iterations, 3) << "solve " << k;
    EXPECT_GT(petsc[k].linear_iterations, 3); // an incomplete factorization, not a direct solve
    for (const auto *r : {&ours, &single, &half}) {
      EXPECT_LT(rel((*r)[k].CL, petsc[k].CL), 1e-8);
      EXPECT_LT(rel((*r)[k].CM, petsc[k].CM), 1e-8);
      EXPECT_LT((*r)[k].true_residual, 10 * o.solver.rtol);
    }
  }
  ASSERT_EQ(stacked.size(), 4u);
  ASSERT_EQ(one_by_one.size(), 4u);
  for (std::size_t k = 0; k < stacked.size(); ++k) {
    EXPECT_LT(rel(stacked[k].CL, one_by_one[k].CL), 1e-8);
    EXPECT_LT(rel(stacked[k].CM, one_by_one[k].CM), 1e-8);
    EXPECT_LT(stacked[k].true_residual, 10 * o.solver.rtol);
    const std::size_t f = k - k % 2; // the frequency's first mode
    EXPECT_EQ(stacked[k].linear_iterations, stacked[f].linear_iterations); // one iteration for both
    EXPECT_LE(stacked[k].linear_iterations,
              std::max(one_by_one[f].linear_iterations, one_by_one[f + 1].linear_iterations) + 3);
  }
}

// The preconditioning matrix changes the iterations, never the answer: the
// exact Jacobian, the first-order one and the compact compression of the
// exact one give the same loads to the solve tolerance.
TEST(Lfd, PreconditioningMatricesGiveTheSameAnswers) {
  const Case c = parabolic_case();
  LfdOptions o = tight_options();
  o.k_red = {0.4, 1.5};
  o.modes = {"pitch", "plunge"};
  std::vector<std::vector<LfdEntry>> all;
  for (auto m : {LfdOptions::PcMatrix::Exact, LfdOptions::PcMatrix::FirstOrder, LfdOptions::PcMatrix::Compact}) {
    o.pc_matrix = m;
    all.push_back(run(c, o));
    ASSERT_EQ(all.back().size(), 4u);
  }
  for (std::size_t k = 0; k < 4; ++k)
    for (int p = 1; p < 3; ++p) {
      EXPECT_LT(rel(all[p][k].CL, all[0][k].CL), 1e-8) << "matrix " << p << " solve " << k;
      EXPECT_LT(rel(all[p][k].CM, all[0][k].CM), 1e-8) << "matrix " << p << " solve " << k;
      EXPECT_LT(all[p][k].true_residual, 10 * o.solver.rtol);
    }
}

// The lfd operator at a complex Laplace variable (solvers/lfd_laplace.hpp):
// on the imaginary axis, κ = i k, it is the lfd GAF at k_red = k; off it, ∂Q/∂κ
// from the extra solve matches central differences along the real and along
// the imaginary direction (Q analytic: the real shift ρV, the real part of
// the motion source and of the grid velocity in the loads are consistent
// with the imaginary ones the lfd has always used).
TEST(LfdLaplace, ImaginaryAxisIsTheLfdAndTheDerivativeMatchesFiniteDifferences) {
  const Case c = parabolic_case(0.4);
  LfdOptions o = tight_options();
  o.k_red = {0.5};
  o.modes = {"plunge", "pitch"};
  o.pitch_axis = 0.4;
  const auto r = run(c, o);
  ASSERT_EQ(r.size(), 2u);
  LaplaceGaf<2> g;
  ASSERT_EQ(g.setup(PETSC_COMM_WORLD, c.p, c.q, o), 0);
  Eigen::MatrixXcd Q, dQ, Qp, Qm, unused;
  ASSERT_EQ(g.evaluate(cplx(0.0, 0.5), &Q, nullptr), 0);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      EXPECT_LT(std::abs(Q(i, j) - r[j].generalized_force[i]), 1e-9 * (1.0 + Q.norm())) << i << "," << j;
  const cplx k0(-0.15, 0.5);
  ASSERT_EQ(g.evaluate(k0, &Q, &dQ), 0);
  for (const cplx h : {cplx(1e-4, 0.0), cplx(0.0, 1e-4)}) {
    ASSERT_EQ(g.evaluate(k0 + h, &Qp, nullptr), 0);
    ASSERT_EQ(g.evaluate(k0 - h, &Qm, nullptr), 0);
    const Eigen::MatrixXcd fd = (Qp - Qm) / (2.0 * h);
    std::printf("dQ/dkappa %.6e, central difference along %s: relative difference %.2e\n", dQ.norm(),
                h.real() != 0 ? "Re" : "Im", (fd - dQ).norm() / dQ.norm());
    EXPECT_LT((fd - dQ).norm(), 1e-6 * dQ.norm());
  }
  // Q really varies with the real part of κ (the check above is not vacuous)
  ASSERT_EQ(g.evaluate(cplx(0.0, 0.5), &Qp, nullptr), 0);
  EXPECT_GT((Q - Qp).norm(), 1e-2 * Q.norm());
}
