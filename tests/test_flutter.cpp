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
