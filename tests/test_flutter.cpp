// Flutter of the typical section (solvers/flutter_*.hpp) on Theodorsen's
// incompressible aerodynamics (physics/theodorsen.hpp):
//  - the GAF -> section conversion (flutter_model.hpp, Eq. 2) reproduces the
//    textbook flutter determinant built from Theodorsen's L and M directly
//    (h down per semichord; Hodges & Pierce 2011, Eqs. 5.301-5.303);
//  - without aerodynamics, the p-k roots are the structural frequencies;
//  - p-k and k (V-g) agree on the flutter point, and both agree with a brute-
//    force solution of the flutter determinant (grid search + Newton, on the
//    analytic C(k), no spline);
//  - divergence is found where the static determinant vanishes, and is not
//    reported as flutter.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/theodorsen.hpp"
#include "solvers/flutter_schur.hpp"
#include "solvers/flutter_solver.hpp"

using namespace sdeu;
using cplx = std::complex<double>;

namespace {

// Hodges & Pierce's example section (Sec. 5.6): a = -1/5, e = -1/10
// (x_alpha = e - a = 1/10), mu = 20, r^2 = 6/25, sigma = 2/5
TypicalSection hp_section() {
  TypicalSection s;
  s.a = -0.2, s.x_alpha = 0.1, s.r_alpha2 = 0.24, s.omega_ratio = 0.4, s.mu = 20.0;
  return s;
}

GafTable theodorsen_table(double pitch_axis, double k_max = 3.0, int n = 151) {
  std::vector<double> ks;
  std::vector<Matrix2c> qs;
  for (int i = 0; i < n; ++i) {
    const double k = k_max * i / (n - 1);
    const TheodorsenGaf g = theodorsen_gaf(k, pitch_axis);
    Matrix2c q;
    q << g.q[0][0], g.q[0][1], g.q[1][0], g.q[1][1];
    ks.push_back(k), qs.push_back(q);
  }
  return GafTable(ks, qs);
}

// The flutter determinant in textbook form: Theodorsen's lift L (up) and
// moment M (nose-up) in h/b (down) and alpha, divided by m b w_a^2 and
// m b^2 w_a^2; w = omega/omega_alpha, u = U/(b omega_alpha), kb = w/u.
cplx textbook_determinant(const TypicalSection &s, double w, double u) {
  const double pi = M_PI, a = s.a, k = w / u;
  const cplx i(0.0, 1.0), c = theodorsen_function(k), circ = 1.0 + i * k * (0.5 - a);
  // L / (rho U^2 b) = l_h h/b + l_a alpha ; M / (2 rho U^2 b^2) = m_h h/b + m_a alpha
  const cplx l_h = -pi * k * k + 2.0 * pi * c * i * k;
  const cplx l_a = pi * i * k + pi * a * k * k + 2.0 * pi * c * circ;
  const cplx m_h = -0.5 * pi * a * k * k + pi * (a + 0.5) * c * i * k;
  const cplx m_a = -0.5 * pi * (0.5 - a) * i * k + 0.5 * pi * (0.125 + a * a) * k * k + pi * (a + 0.5) * c * circ;
  const double f = u * u / (pi * s.mu); // rho U^2 b / (m b w_a^2)
  const cplx d11 = -w * w + s.omega_ratio * s.omega_ratio + f * l_h, d12 = -w * w * s.x_alpha + f * l_a;
  const cplx d21 = -w * w * s.x_alpha - 2.0 * f * m_h, d22 = (1.0 - w * w) * s.r_alpha2 - 2.0 * f * m_a;
  return d11 * d22 - d12 * d21;
}

// Flutter by brute force: the least |D| on a (w, u) grid, then Newton on
// (Re D, Im D) = 0 with finite-difference derivatives.
void brute_force_flutter(const TypicalSection &s, double *w_f, double *u_f) {
  double best = 1e300, w = 0, u = 0;
  for (int iu = 0; iu < 200; ++iu)
    for (int iw = 0; iw < 200; ++iw) {
      const double uu = 0.5 + 5.0 * iu / 199.0, ww = 0.1 + 1.4 * iw / 199.0;
      const double d = std::abs(textbook_determinant(s, ww, uu)) / (1.0 + std::pow(uu, 4));
      if (d < best) best = d, w = ww, u = uu;
    }
  for (int it = 0; it < 50; ++it) {
    const cplx d = textbook_determinant(s, w, u), h = 1e-7;
    const cplx dw = (textbook_determinant(s, w + 1e-7, u) - d) / h, du = (textbook_determinant(s, w, u + 1e-7) - d) / h;
    const double j11 = dw.real(), j12 = du.real(), j21 = dw.imag(), j22 = du.imag(), det = j11 * j22 - j12 * j21;
    const double dx = (j22 * d.real() - j12 * d.imag()) / det, dy = (-j21 * d.real() + j11 * d.imag()) / det;
    w -= dx, u -= dy;
    if (std::abs(dx) + std::abs(dy) < 1e-13) break;
  }
  *w_f = w, *u_f = u;
}

FlutterResult flutter_of(const TypicalSection &s, const GafTable &g, FlutterMethod m) {
  FlutterOptions o;
  o.method = m;
  o.speed_min = 0.02, o.speed_max = 1.5, o.speeds = 150;
  return solve_flutter(s, g, o);
}

} // namespace

TEST(Theodorsen, FunctionLimitsAndKnownValue) {
  EXPECT_NEAR(std::abs(theodorsen_function(1e-8) - 1.0), 0.0, 1e-6);
  // C -> 1/2 as k -> infinity; the known minimum of Re C, about 0.5 with Im C
  // near -0.18 at k = 0.3 (Bisplinghoff et al., Fig. 5-20)
  EXPECT_NEAR(theodorsen_function(200.0).real(), 0.5, 1e-3);
  const cplx c03 = theodorsen_function(0.3);
  EXPECT_NEAR(c03.real(), 0.6650, 2e-3);
  EXPECT_NEAR(c03.imag(), -0.1793, 2e-3);
}

TEST(FlutterModel, GafConversionMatchesTextbookDeterminant) {
  // Eq. (1) with A from Eq. (2) on Theodorsen's loads as sdeu GAFs must vanish
  // where the textbook determinant does, and equal it up to det(M)-free scaling:
  // both are det of the same 2x2 matrix (rows scaled identically).
  for (double a : {-0.4, -0.2, 0.1}) {
    TypicalSection s = hp_section();
    s.a = a;
    for (double w : {0.3, 0.7}) {
      for (double u : {1.0, 2.5}) {
        const double kred = 2.0 * w / u;
        const TheodorsenGaf g = theodorsen_gaf(kred, s.pitch_axis());
        Matrix2c q;
        q << g.q[0][0], g.q[0][1], g.q[1][0], g.q[1][1];
        const Matrix2c d = -w * w * s.mass() + s.stiffness() - u * u / (2.0 * M_PI * s.mu) * section_aero_matrix(q);
        const cplx ref = textbook_determinant(s, w, u);
        EXPECT_LT(std::abs(d.determinant() - ref), 1e-12 * (1.0 + std::abs(ref))) << "a " << a << " w " << w << " u " << u;
      }
    }
  }
}

TEST(FlutterModel, SplineInterpolatesKnotsAndLinearData) {
  std::vector<double> ks = {0.0, 0.1, 0.25, 0.5, 1.0};
  std::vector<Matrix2c> qs;
  for (double k : ks) qs.push_back(Matrix2c::Constant(cplx(1.0 + 2.0 * k, -3.0 * k)));
  const GafTable t(ks, qs);
  for (double k : {0.0, 0.05, 0.25, 0.7, 1.3}) EXPECT_LT(std::abs(t.at(k)(1, 0) - cplx(1.0 + 2.0 * k, -3.0 * k)), 1e-13);
  const GafTable th = theodorsen_table(0.4, 2.0, 41); // dk 0.05: spline error on C(k) well below 1e-3
  const TheodorsenGaf g = theodorsen_gaf(0.333, 0.4);
  EXPECT_LT(std::abs(th.at(0.333)(1, 1) - g.q[1][1]), 1e-4);
}

TEST(Flutter, ZeroAerodynamicsGivesTheStructuralFrequencies) {
  const TypicalSection s = hp_section();
  const GafTable zero({0.0, 1.0, 2.0}, {Matrix2c::Zero(), Matrix2c::Zero(), Matrix2c::Zero()});
  const auto w = structural_frequencies(s);
  // det(K - w^2 M) = 0 by hand: (s^2 - w^2)(r^2 - r^2 w^2) - x^2 w^4 = 0
  for (double wi : w) {
    const double det = (0.16 - wi * wi) * (0.24 - 0.24 * wi * wi) - 0.01 * std::pow(wi, 4);
    EXPECT_LT(std::abs(det), 1e-14);
  }
  const FlutterResult r = flutter_of(s, zero, FlutterMethod::PK);
  ASSERT_EQ(r.branches.size(), 2u);
  for (int b = 0; b < 2; ++b) {
    ASSERT_FALSE(r.branches[b].empty());
    for (const auto &p : r.branches[b]) {
      EXPECT_NEAR(p.frequency_ratio, w[b], 1e-12);
      EXPECT_NEAR(p.damping, 0.0, 1e-12);
    }
  }
  EXPECT_TRUE(r.flutter.empty());
  EXPECT_LT(r.divergence_speed_index, 0.0);
  EXPECT_TRUE(flutter_of(s, zero, FlutterMethod::K).flutter.empty());
}

TEST(Flutter, PkAndKAgreeWithTheFlutterDeterminant) {
  const TypicalSection s = hp_section();
  const GafTable g = theodorsen_table(s.pitch_axis());
  const FlutterResult pk = flutter_of(s, g, FlutterMethod::PK), kk = flutter_of(s, g, FlutterMethod::K);
  ASSERT_FALSE(pk.flutter.empty());
  ASSERT_FALSE(kk.flutter.empty());
  double w_f, u_f;
  brute_force_flutter(s, &w_f, &u_f);
  const auto &a = pk.flutter.front(), &b = kk.flutter.front();
  std::printf("Hodges-Pierce section on Theodorsen: p-k U/(b w_a) %.5f w/w_a %.5f; k %.5f %.5f; determinant %.5f %.5f\n",
              a.reduced_speed, a.frequency_ratio, b.reduced_speed, b.frequency_ratio, u_f, w_f);
  EXPECT_NEAR(a.reduced_speed / b.reduced_speed, 1.0, 5e-3); // the bound; in fact ~1e-6
  EXPECT_NEAR(a.frequency_ratio / b.frequency_ratio, 1.0, 5e-3);
  EXPECT_NEAR(a.reduced_speed / u_f, 1.0, 5e-3);
  EXPECT_NEAR(a.frequency_ratio / w_f, 1.0, 5e-3);
  EXPECT_NEAR(a.k_red, 2.0 * w_f / u_f, 5e-3 * a.k_red);
  EXPECT_NEAR(a.speed_index, a.reduced_speed / std::sqrt(s.mu), 1e-12);
  // the flutter mode's damping goes from negative to positive there
  EXPECT_EQ(a.branch, b.branch);
}

TEST(Flutter, StructuralDampingRaisesTheFlutterSpeedInBothMethods) {
  TypicalSection s = hp_section();
  const GafTable g = theodorsen_table(s.pitch_axis());
  const double v0 = flutter_of(s, g, FlutterMethod::PK).flutter.front().speed_index;
  s.g_h = 0.02, s.g_alpha = 0.02;
  const FlutterResult pk = flutter_of(s, g, FlutterMethod::PK), kk = flutter_of(s, g, FlutterMethod::K);
  ASSERT_FALSE(pk.flutter.empty());
  ASSERT_FALSE(kk.flutter.empty());
  EXPECT_GT(pk.flutter.front().speed_index, v0);
  EXPECT_NEAR(pk.flutter.front().speed_index / kk.flutter.front().speed_index, 1.0, 5e-3);
}

TEST(Flutter, DivergenceIsReportedApartFromFlutter) {
  // quasi-steady: A(0) = [[0, -4 pi], [0, 4 pi (a + 1/2)]], so det(K - q A(0)) =
  // sigma^2 (r^2 - 4 pi (a + 1/2) q): V_D^2 = 2 pi q = r^2 / (2 (a + 1/2))
  TypicalSection s = hp_section();
  s.a = 0.3; // elastic axis well aft of the quarter chord
  const GafTable g = theodorsen_table(s.pitch_axis());
  const double vd = std::sqrt(s.r_alpha2 / (2.0 * (s.a + 0.5)));
  const FlutterResult r = flutter_of(s, g, FlutterMethod::PK);
  EXPECT_NEAR(r.divergence_speed_index, vd, 1e-10);
  for (const auto &f : r.flutter) EXPECT_GT(f.frequency_ratio, 1e-3) << "a static root reported as flutter";
}

// ---- the Schur-complement eigenproblem (solvers/flutter_schur.hpp) ----
// Aerodynamics analytic in the Laplace variable: Theodorsen's loads with
// ik -> sb = kappa/2 (semichord), k^2 -> -sb^2, and R. T. Jones's
// approximation C(sb) = 1 - 0.165 sb/(sb + 0.0455) - 0.335 sb/(sb + 0.3)
// (Bisplinghoff, Ashley & Halfman 1955, Eq. 5-324), a rational function, so
// S(p) is defined off the imaginary axis. On the imaginary axis the same
// model is tabulated for p-k.
namespace {

Matrix2c jones_gaf(cplx kappa, double pitch_axis) {
  const double pi = M_PI, a = 2.0 * pitch_axis - 1.0;
  const cplx sb = 0.5 * kappa;
  const cplx c = 1.0 - 0.165 * sb / (sb + 0.0455) - 0.335 * sb / (sb + 0.3);
  const cplx circ = 1.0 + sb * (0.5 - a);
  Matrix2c q;
  q << -2.0 * pi * sb * sb - 4.0 * pi * sb * c, pi * sb - pi * a * sb * sb + 2.0 * pi * c * circ,
      -pi * a * sb * sb - 2.0 * pi * sb * (a + 0.5) * c,
      -0.5 * pi * (0.5 - a) * sb - 0.5 * pi * (0.125 + a * a) * sb * sb + pi * (a + 0.5) * c * circ;
  return q;
}

GafTable jones_table(double pitch_axis, double dk, double k_max = 3.0) {
  std::vector<double> ks;
  std::vector<Matrix2c> qs;
  for (int i = 0; i * dk <= k_max + 1e-12; ++i) ks.push_back(i * dk), qs.push_back(jones_gaf(cplx(0.0, i * dk), pitch_axis));
  return GafTable(ks, qs);
}

SchurModel jones_model(const TypicalSection &s, int *calls = nullptr) {
  SchurModel m;
  m.mass = s.mass(), m.stiffness = s.stiffness(), m.mu = s.mu;
  const double xp = s.pitch_axis();
  m.aero = [xp, calls](cplx kappa, Eigen::MatrixXcd *A, Eigen::MatrixXcd *dA) {
    if (calls) ++*calls;
    *A = section_aero_matrix(jones_gaf(kappa, xp));
    const cplx h = 1e-5; // central difference of an analytic function: error ~h^2 |A'''|
    *dA = section_aero_matrix((jones_gaf(kappa + h, xp) - jones_gaf(kappa - h, xp)) / (2.0 * h));
  };
  return m;
}

} // namespace

TEST(FlutterSchur, ZeroAerodynamicsGivesTheStructuralFrequencies) {
  const TypicalSection s = hp_section();
  SchurModel m = jones_model(s);
  m.aero = [](cplx, Eigen::MatrixXcd *A, Eigen::MatrixXcd *dA) { *A = Eigen::MatrixXcd::Zero(2, 2), *dA = *A; };
  const auto w = structural_frequencies(s);
  for (int b = 0; b < 2; ++b) {
    const SchurEigen e = schur_eigenvalue(m, 1.0, cplx(0.01, 1.05 * w[b]), {}, SchurOptions{});
    EXPECT_NEAR(e.p.real(), 0.0, 1e-12);
    EXPECT_NEAR(e.p.imag(), w[b], 1e-12);
  }
}

TEST(FlutterSchur, DerivativeOfTheEigenvalueMatchesFiniteDifferences) {
  const TypicalSection s = hp_section();
  const SchurModel m = jones_model(s);
  const double u = 1.8, h = 1e-5;
  const SchurEigen e = schur_eigenvalue(m, u, cplx(0.0, 0.6), {}, SchurOptions{});
  const cplx fd = (schur_eigenvalue(m, u + h, e.p, e.x, SchurOptions{}).p - schur_eigenvalue(m, u - h, e.p, e.x, SchurOptions{}).p) / (2.0 * h);
  EXPECT_NEAR(std::abs(e.dp_du - fd) / std::abs(fd), 0.0, 1e-6);
  // S(p) x = 0 with x != 0 at the converged p: det S vanishes
  Eigen::MatrixXcd A, dA;
  m.aero(2.0 * e.p / u, &A, &dA);
  const Eigen::MatrixXcd S = e.p * e.p * m.mass + m.stiffness - u * u / (2.0 * M_PI * s.mu) * A;
  EXPECT_LT(std::abs(S.determinant()), 1e-10);
  EXPECT_LE(e.iterations, 8); // quadratic convergence from p-k's neighbourhood
}

TEST(FlutterSchur, AgreesWithPkAndTheGapIsTheKInterpolationError) {
  const TypicalSection s = hp_section();
  int calls = 0;
  const SchurModel m = jones_model(s, &calls);
  double gap_before = 1e300;
  SchurFlutter f;
  for (double dk : {0.3, 0.15, 0.075}) {
    const FlutterResult pk = flutter_of(s, jones_table(s.pitch_axis(), dk), FlutterMethod::PK);
    ASSERT_FALSE(pk.flutter.empty());
    const FlutterPoint &a = pk.flutter.front();
    calls = 0;
    f = schur_flutter_point(m, a.reduced_speed, cplx(0.0, a.frequency_ratio), SchurOptions{});
    const double gap = std::abs(a.reduced_speed / f.reduced_speed - 1.0);
    std::printf("k spacing %.2f: p-k U_f %.6f w_f %.6f, schur U_f %.6f w_f %.6f (%d speed its, %d evaluations), "
                "gap %.2e\n", dk, a.reduced_speed, a.frequency_ratio, f.reduced_speed, f.frequency_ratio,
                f.speed_iterations, calls, gap);
    EXPECT_LT(gap, 5e-3); // the bound
    EXPECT_NEAR(a.frequency_ratio / f.frequency_ratio, 1.0, 5e-3);
    // the p-k error is the spline's (O(dk^4) for a smooth function): it falls
    // at least 4x with each halving of dk, down to p-k's own bisection
    // tolerance in speed (FlutterOptions::speed_tol, 1e-6)
    EXPECT_LT(gap, std::max(0.25 * gap_before, 2e-6));
    gap_before = gap;
  }
  // the damping crossing itself, located to 1e-4 in speed: Re p < 0 just
  // below, > 0 just above
  const SchurEigen lo = schur_eigenvalue(m, f.reduced_speed * (1.0 - 1e-4), f.p, {}, SchurOptions{});
  const SchurEigen hi = schur_eigenvalue(m, f.reduced_speed * (1.0 + 1e-4), f.p, {}, SchurOptions{});
  EXPECT_LT(lo.p.real(), 0.0);
  EXPECT_GT(hi.p.real(), 0.0);
  EXPECT_NEAR(f.p.real(), 0.0, 1e-9);
  EXPECT_NEAR(f.k_red, 2.0 * f.frequency_ratio / f.reduced_speed, 1e-12);
}

// The p-k and k crossings themselves, located to 1e-4 in speed: on the same
// table, the flutter branch's p-k eigenvalue has Re p < 0 just below the
// reported speed and > 0 just above (the bisection's tolerance is 1e-6).
TEST(Flutter, DampingCrossingLocatedTo1e4InSpeed) {
  const TypicalSection s = hp_section();
  const GafTable g = theodorsen_table(s.pitch_axis());
  for (FlutterMethod m : {FlutterMethod::PK, FlutterMethod::K}) {
    const FlutterResult r = flutter_of(s, g, m);
    ASSERT_FALSE(r.flutter.empty());
    const FlutterPoint &f = r.flutter.front();
    const cplx p0(0.0, f.frequency_ratio);
    const cplx lo = pk_eigenvalue(s, g, f.reduced_speed * (1.0 - 1e-4), p0), hi = pk_eigenvalue(s, g, f.reduced_speed * (1.0 + 1e-4), p0);
    EXPECT_LT(lo.real(), 0.0) << (m == FlutterMethod::PK ? "p-k" : "k");
    EXPECT_GT(hi.real(), 0.0) << (m == FlutterMethod::PK ? "p-k" : "k");
    EXPECT_NEAR(lo.imag(), f.frequency_ratio, 1e-3);
  }
}
