// Planform files and the section loft (mesh/wing.hpp): the errors name file,
// line and value; a section at a defining station is that station's shape
// (the NACA 0012 against its formula), midway between a NACA 0012 and a
// NACA 0024 the loft is the NACA 0018 (the 4-digit thickness is linear in
// t, and the sharp-TE closure x_c does not depend on t), the twist is a
// rotation about the leading edge; the shipped LANN wing reads.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "mesh/wing.hpp"

using namespace sdeu;

namespace {

std::string write_file(const std::string &name, const std::string &text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The error message of read_wing on `text` ("" if it does not throw).
std::string wing_error(const std::string &text) {
  const std::string path = write_file("bad.wing", text);
  try {
    read_wing(path, SDEU_DATA_DIR);
  } catch (const std::exception &e) {
    return e.what();
  }
  return "";
}

// max over the resampled points of |z − z_exact(x)| on both surfaces
template <class F> double max_deviation(const ResampledSection &r, F z_upper) {
  double e = 0.0;
  for (std::size_t k = 0; k < r.xl.size(); ++k) {
    e = std::max(e, std::abs(r.zu[k] - z_upper(r.xu[k])));
    e = std::max(e, std::abs(r.zl[k] + z_upper(r.xl[k])));
  }
  return e;
}

double naca4_half_thickness(double t, double x) { return 5.0 * t * naca4_thickness_shape(std::max(x, 0.0)); }

} // namespace

TEST(WingFile, ErrorsNameLineAndValue) {
  const std::string head = "# a comment line\n";
  struct Case {
    std::string text, want1, want2;
  } cases[] = {
      {head + "0 0 0 1 0\n", "line 2", "expected 6 fields"},
      {head + "0 0 0 1 0 naca0012\n0.5 0 0 abc 0 naca0012\n", "line 3", "chord 'abc' is not a number"},
      {head + "0 0 0 1 0 naca0012\n0.5 0 0 1 0 naca0012\n0.5 0 0 1 0 naca0012\n", "line 4", "y = 0.5 does not increase"},
      {head + "0 0 0 1 0 naca0012\n1 0 0 -0.5 0 naca0012\n", "line 3", "chord -0.5 <= 0"},
      {head + "0 0 0 1 0 naca0012\n1 0 0 1 0 nosuch.dat\n", "line 3", "unknown section 'nosuch.dat'"},
      {head + "0.1 0 0 1 0 naca0012\n1 0 0 1 0 naca0012\n", "line 2", "y = 0.1 must be 0"},
      {head + "0 0 0 1 0 naca0012\n", "bad.wing", "need at least 2"},
      {head + "0 0 0 1 0 naca0012\n1 0 0 1 0 parabolic:0.7\n", "line 3", "parabolic:0.7"},
  };
  for (const Case &c : cases) {
    const std::string msg = wing_error(c.text);
    EXPECT_NE(msg.find("bad.wing"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.want1), std::string::npos) << "message: " << msg;
    EXPECT_NE(msg.find(c.want2), std::string::npos) << "message: " << msg;
  }
  EXPECT_EQ(wing_error(head + "0 0 0 1 0 naca0012  # root\n\n1 0.5 0 0.5 -2 parabolic:0.05\n"), "");
}

TEST(WingLoft, StationReproducesSectionAndMidwayIsTheMean) {
  const std::string path = write_file("loft.wing", "0 0 0 2 0 naca0012\n1 0.5 0.1 1 0 naca0024\n");
  const Wing w = read_wing(path, SDEU_DATA_DIR);
  ASSERT_EQ(w.stations.size(), 2u);
  EXPECT_DOUBLE_EQ(w.planform_area(), 1.5);
  // the 801-point NACA spline reproduces the formula to ~1e-6 chords (airfoil.hpp); the
  // resampling evaluates that spline, its bisection in x is converged to 1e-15
  const double tol = 1e-5;
  const WingSection root = wing_section_at(w, 0.0);
  EXPECT_DOUBLE_EQ(root.chord, 2.0);
  EXPECT_LT(max_deviation(resample_section(root.shape), [](double x) { return naca4_half_thickness(0.12, x); }), tol);
  const WingSection mid = wing_section_at(w, 0.5);
  EXPECT_DOUBLE_EQ(mid.chord, 1.5);
  EXPECT_DOUBLE_EQ(mid.x_le, 0.25);
  EXPECT_DOUBLE_EQ(mid.z_le, 0.05);
  EXPECT_LT(max_deviation(resample_section(mid.shape), [](double x) { return naca4_half_thickness(0.18, x); }), tol);
  // and not the 0012 or the 0024: the test can fail
  EXPECT_GT(max_deviation(resample_section(mid.shape), [](double x) { return naca4_half_thickness(0.12, x); }), 0.01);
  // both trailing edges closed at the NACA closure x_c
  EXPECT_NEAR(mid.shape.te_x, naca4_closure_x(), 1e-12);
  EXPECT_NEAR(mid.shape.te_y, 0.0, 1e-12);
}

TEST(WingLoft, TwistRotatesAboutTheLeadingEdge) {
  const std::string path = write_file("twist.wing", "0 0 0 1 0 naca0012\n2 0 0 1 10 naca0012\n");
  const Wing w = read_wing(path, SDEU_DATA_DIR);
  const double xc = naca4_closure_x();
  for (double y : {1.0, 2.0}) {
    const WingSection s = wing_section_at(w, y);
    const double t = s.twist_deg * M_PI / 180.0;
    EXPECT_DOUBLE_EQ(s.twist_deg, 5.0 * y);
    // nose up: the trailing edge goes down, at the same distance from the LE
    EXPECT_NEAR(s.shape.te_x, xc * std::cos(t), 1e-12);
    EXPECT_NEAR(s.shape.te_y, -xc * std::sin(t), 1e-12);
    const auto le = s.shape.point(s.shape.s_le);
    EXPECT_NEAR(le[0], 0.0, 1e-12);
    EXPECT_NEAR(le[1], 0.0, 1e-12);
    // rotated back, every point is on the untwisted NACA 0012
    double e = 0.0;
    for (std::size_t n = 0; n < s.shape.size(); ++n) {
      const double x = std::cos(t) * s.shape.x[n] - std::sin(t) * s.shape.y[n];
      const double z = std::sin(t) * s.shape.x[n] + std::cos(t) * s.shape.y[n];
      e = std::max(e, std::abs(std::abs(z) - naca4_half_thickness(0.12, x)));
    }
    EXPECT_LT(e, 1e-5);
  }
}

TEST(WingFile, LannWingShips) {
  const Wing w = read_wing(std::string(SDEU_DATA_DIR) + "/lann/lann.wing", SDEU_DATA_DIR);
  ASSERT_EQ(w.stations.size(), 8u);
  EXPECT_DOUBLE_EQ(w.semispan(), 1.0);
  EXPECT_DOUBLE_EQ(w.root_chord(), 0.3606);
  // aspect ratio (2s)²/(2 S) = 7.92 (reference README), taper 0.40
  EXPECT_NEAR(2.0 / w.planform_area(), 7.92, 0.01);
  EXPECT_NEAR(w.stations.back().chord / w.root_chord(), 0.40, 0.005);
  // the section files carry the twist: the root leading edge lies above its trailing edge
  // (+2.49 deg: z_LE − z_TE = tan(2.49°) of the chord, within the 0.03 %c of the data's digits)
  const WingSection root = wing_section_at(w, 0.0);
  const auto le = root.shape.point(root.shape.s_le);
  EXPECT_NEAR(std::atan2(le[1] - root.shape.te_y, root.shape.te_x - le[0]) * 180 / M_PI, 2.49, 0.02);
}
