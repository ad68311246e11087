// The N-DOF flutter solution and the modal structure file
// (solvers/flutter_structure_file.hpp), PETSc-free:
//  - the typical section written as a modal model (plunge per chord up and
//    pitch, generalized masses per m c^2, mu unchanged, T = 1) gives the
//    section's flutter point, by p-k and by k: the wing nondimensionalization
//    (mu = M_ref/(pi rho b^2 S c), q = U_r^2/(2 pi mu)) is the section's;
//  - a third mode that the air does not couple leaves the flutter point as it is
//    and appears as its own undamped branch;
//  - zero aerodynamics returns the structural frequencies of a coupled 3-mode
//    model exactly;
//  - bad files are refused with the line named.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "physics/theodorsen.hpp"
#include "solvers/flutter_solver.hpp"
#include "solvers/flutter_structure_file.hpp"

using namespace sdeu;
using cplx = std::complex<double>;

namespace {

std::string write(const std::string &name, const std::string &text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TypicalSection hp_section() { // Hodges & Pierce, Sec. 5.6 (as tests/test_flutter.cpp)
  TypicalSection s;
  s.a = -0.2, s.x_alpha = 0.1, s.r_alpha2 = 0.24, s.omega_ratio = 0.4, s.mu = 20.0;
  return s;
}

// Theodorsen's GAFs, with `extra` further modes that the air does not couple
GafTable theodorsen_table(double pitch_axis, int extra = 0) {
  std::vector<double> ks;
  std::vector<Eigen::MatrixXcd> qs;
  for (int i = 0; i <= 150; ++i) {
    const double k = 3.0 * i / 150;
    const TheodorsenGaf g = theodorsen_gaf(k, pitch_axis);
    Eigen::MatrixXcd q = Eigen::MatrixXcd::Zero(2 + extra, 2 + extra);
    q.topLeftCorner(2, 2) << g.q[0][0], g.q[0][1], g.q[1][0], g.q[1][1];
    ks.push_back(k), qs.push_back(q);
  }
  return GafTable(ks, qs);
}

std::string section_as_modes(const TypicalSection &s, const std::string &extra = "") {
  char text[512];
  std::snprintf(text, sizeof text,
                "# the typical section in modal form\nmu %.17g\nmode plunge 1 %.17g 0 plunge\n"
                "mode pitch %.17g 1 0 pitch   # r_alpha^2/4: per m c^2\ncoupling plunge pitch %.17g\n%s",
                s.mu, s.omega_ratio, s.r_alpha2 / 4.0, -s.x_alpha / 2.0, extra.c_str());
  return text;
}

FlutterOptions sweep(FlutterMethod m) {
  FlutterOptions o;
  o.method = m;
  o.speed_min = 0.02, o.speed_max = 1.5, o.speeds = 150;
  return o;
}

} // namespace

TEST(FlutterModal, TheSectionAsAModalModelHasTheSectionsFlutterPoint) {
  const TypicalSection s = hp_section();
  const FlutterStructure m = read_flutter_structure(write("section.modes", section_as_modes(s)));
  ASSERT_EQ(m.dofs(), 2);
  const GafTable g = theodorsen_table(s.pitch_axis());
  const auto w2 = structural_frequencies(s), wn = structural_frequencies(m);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(wn[i], w2[i], 1e-12);
  for (FlutterMethod method : {FlutterMethod::PK, FlutterMethod::K}) {
    const FlutterResult a = solve_flutter(s, g, sweep(method)), b = solve_flutter(m, g, sweep(method));
    ASSERT_FALSE(a.flutter.empty());
    ASSERT_FALSE(b.flutter.empty());
    const FlutterPoint &x = a.flutter.front(), &y = b.flutter.front();
    std::printf("%s: section V_f %.7f w_f %.7f, modal V_f %.7f w_f %.7f\n", method == FlutterMethod::PK ? "p-k" : "k",
                x.speed_index, x.frequency_ratio, y.speed_index, y.frequency_ratio);
    // the same determinant up to the factor det(D'^T D'/4) = 1/4: the same
    // roots, located to the bisection tolerance (1e-6 relative)
    EXPECT_NEAR(y.speed_index / x.speed_index, 1.0, 3e-6);
    EXPECT_NEAR(y.frequency_ratio / x.frequency_ratio, 1.0, 3e-6);
    EXPECT_EQ(y.branch, x.branch);
  }
}

TEST(FlutterModal, AModeTheAirDoesNotCoupleLeavesTheFlutterPoint) {
  const TypicalSection s = hp_section();
  const FlutterStructure m = read_flutter_structure(write("three.modes", section_as_modes(s, "mode other 2 3.5 0 flap\n")));
  ASSERT_EQ(m.dofs(), 3);
  const FlutterResult a = solve_flutter(s, theodorsen_table(s.pitch_axis()), sweep(FlutterMethod::PK));
  const FlutterResult b = solve_flutter(m, theodorsen_table(s.pitch_axis(), 1), sweep(FlutterMethod::PK));
  ASSERT_EQ(b.branches.size(), 3u);
  ASSERT_FALSE(b.flutter.empty());
  EXPECT_NEAR(b.flutter.front().speed_index / a.flutter.front().speed_index, 1.0, 3e-6);
  for (const auto &p : b.branches[2]) { // the third branch: 3.5, undamped, at every speed
    EXPECT_NEAR(p.frequency_ratio, 3.5, 1e-9);
    EXPECT_NEAR(p.damping, 0.0, 1e-9);
  }
}

TEST(FlutterModal, ZeroAerodynamicsGivesTheStructuralFrequencies) {
  const FlutterStructure m = read_flutter_structure(write(
      "coupled.modes", "mu 40\nmode bend 1 0.5 0 file:b.txt\nmode twist 0.3 1 0 file:t.txt\nmode bend2 0.7 2.2 0 "
                       "file:/abs/c.txt\ncoupling bend twist 0.1\ncoupling twist bend2 -0.05\n"));
  EXPECT_EQ(m.lfd_modes[0], "file:" + testing::TempDir() + "b.txt"); // relative to the structure file
  EXPECT_EQ(m.lfd_modes[2], "file:/abs/c.txt");
  const auto w = structural_frequencies(m);
  ASSERT_EQ(w.size(), 3u);
  // the frequencies are the roots of det(K - w^2 M) = 0
  for (double x : w) EXPECT_LT(std::abs((m.stiffness - x * x * m.mass).determinant()) / m.stiffness.determinant().real(), 1e-12);
  const Eigen::MatrixXcd zero = Eigen::MatrixXcd::Zero(3, 3);
  const GafTable g({0.0, 1.0, 5.0}, std::vector<Eigen::MatrixXcd>{zero, zero, zero});
  for (int b = 0; b < 3; ++b)
    for (double u : {0.5, 3.0}) {
      const cplx p = pk_eigenvalue(m, g, u, cplx(0.0, 1.02 * w[b]));
      EXPECT_NEAR(p.real(), 0.0, 1e-12);
      EXPECT_NEAR(p.imag(), w[b], 1e-12);
    }
}

TEST(FlutterModal, BadFilesAreRefusedNamingTheLine) {
  auto message = [](const std::string &text) {
    try {
      read_flutter_structure(write("bad.modes", text));
    } catch (const std::exception &e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("mode a 1 1 0 plunge\n").find("no 'mu' line"), std::string::npos);
  EXPECT_NE(message("mu 3\nmodes a 1 1 0 plunge\n").find(":2: unknown keyword modes"), std::string::npos);
  EXPECT_NE(message("mu 3\nmode a 1 -1 0 plunge\n").find(":2: mass and frequency must be > 0"), std::string::npos);
  EXPECT_NE(message("mu 3\nmode a 1 1 0 plunge\nmode b 1 1 0 pitch\ncoupling a b 2\n").find("not positive definite"),
            std::string::npos);
  EXPECT_NE(message("mu 3\nmode a 1 1 0 plunge\ncoupling a c 0.1\n").find(":3: coupling of a and c"), std::string::npos);
  EXPECT_NE(message("mu 3\nmode a 1 1 0 plunge extra\n").find("extra text 'extra'"), std::string::npos);
}
