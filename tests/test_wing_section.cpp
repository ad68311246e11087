// Spanwise wing sections (mesh/wing_section.hpp, physics/section_loads.hpp,
// jacobian/section_load_tangent.hpp):
//  * on a constant-section wing (a NACA 0012 C-grid extruded over unevenly
//    spaced k-lines) the cut at a station between k-lines, on a k-line, at
//    the root and at the tip is the 2D airfoil: one segment per 2D wall face,
//    its midpoint the 2D face centre, chord and leading edge those of the
//    airfoil;
//  * on a swept, tapered wing with dihedral and a constant twist θ the cut
//    between k-lines is the airfoil scaled by the local chord, rotated by θ
//    and moved to the local leading edge (exact: the planform is linear in y),
//    and the section loads of a c_p field attached to the material are
//    invariant: c_l(α = −θ) = the 2D section's c_l at α = 0, likewise c_d, c_m;
//  * with the flow code's wall pressure (surface_pressure) of an extruded 2D
//    state, the section c_l, c_d, c_m equal the 2D C_L, C_D, C_M of
//    integrate_loads, and the first harmonics of section_load_harmonic (pitch,
//    a flow perturbation, in phase and in quadrature) the 2D load_tangent's;
//  * the span integral of the section c_l c, c_d c is the wing's C_L, C_D
//    (midpoint rule per face row, exact), on the swept, tapered, twisted wing;
//  * section_load_harmonic against central differences of section_loads;
//  * bad stations are refused, naming η.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "jacobian/section_load_tangent.hpp"
#include "mesh/grid_factory.hpp"
#include "mesh/mode_kinematics.hpp"
#include "solvers/flow_problem.hpp"
#include "wing_grids_for_tests.hpp"

using namespace sdeu;
using test_grids::Planform;
using test_grids::wing_from_airfoil;

namespace {

Grid airfoil_grid() {
  GridSpec s;
  s.ni = 60;
  s.ni_wake = 10;
  s.nj = 8;
  return make_grid(s);
}

const std::vector<double> &kSpan = test_grids::uneven_span();

std::vector<std::size_t> wall_faces(const Connectivity &conn) {
  std::vector<std::size_t> out;
  for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f)
    if (conn.faces[f].boundary == int(BoundaryKind::Wall)) out.push_back(f);
  return out;
}

// The 2D wall faces: centre, area vector (into the body), and the i of the
// wall cell, which names the matching 3D faces.
struct Wall2D {
  std::vector<std::array<double, 2>> centre, S;
  std::vector<int> i;
};
Wall2D wall_2d(const Grid &g2) {
  const Connectivity c = build_connectivity(g2);
  const std::vector<double> X = gather_coordinates(g2);
  Wall2D w;
  for (std::size_t f : wall_faces(c)) {
    const Face &fa = c.faces[f];
    const double *a = &X[3 * fa.node[0]], *b = &X[3 * fa.node[1]];
    w.centre.push_back({0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])});
    w.S.push_back({b[1] - a[1], -(b[0] - a[0])});
    w.i.push_back(c.cell_index[fa.cell[1]].i);
  }
  return w;
}

// a smooth c_p-like field of the 2D face, different on the two sides
double cp_field(double x, double z) { return -0.8 * std::exp(-8 * x) + 0.3 * std::sin(3 * x) + 2.0 * z + 0.1 * x * x; }

} // namespace

TEST(WingSection, ConstantSectionCutIsTheAirfoil) {
  const Grid g2 = airfoil_grid();
  const Wall2D w2 = wall_2d(g2);
  const Grid g3 = wing_from_airfoil(g2, kSpan, Planform{});
  const Connectivity conn = build_connectivity(g3);
  const std::vector<double> X = gather_coordinates(g3);
  const std::vector<std::size_t> faces = wall_faces(conn);
  ASSERT_EQ(faces.size(), w2.centre.size() * (kSpan.size() - 1));
  // x range of the 2D wall: the airfoil's own leading and trailing edge
  double xmin = 1e300, xmax = -1e300;
  for (int n : wall_nodes(build_connectivity(g2))) {
    const std::vector<double> X2 = gather_coordinates(g2);
    xmin = std::min(xmin, X2[3 * n]), xmax = std::max(xmax, X2[3 * n]);
  }
  // between k-lines, on an interior k-line (y = 0.55 and 0.3), root, tip
  for (double eta : {0.42, 0.55, 0.3, 0.0, 1.0}) {
    const WingSection s = cut_wing_section(conn, X, faces, eta);
    SCOPED_TRACE("eta " + std::to_string(eta));
    EXPECT_EQ(s.y, eta);
    ASSERT_EQ(s.segments.size(), w2.centre.size());
    EXPECT_NEAR(s.x_le, xmin, 1e-15);
    EXPECT_NEAR(s.x_te, xmax, 1e-15);
    EXPECT_NEAR(s.chord, xmax - xmin, 1e-14);
    EXPECT_NEAR(s.twist_deg, 0.0, 1e-12);
    // each segment is a 2D face: midpoint, normal and side
    std::map<int, int> seen;
    for (const SectionSegment &seg : s.segments) {
      const int i = conn.cell_index[conn.faces[faces[seg.wall]].cell[1]].i;
      const int k2 = int(std::find(w2.i.begin(), w2.i.end(), i) - w2.i.begin());
      ASSERT_LT(k2, int(w2.i.size()));
      ++seen[i];
      double p0[3], p1[3];
      edge_point(X.data(), seg.p0, p0);
      edge_point(X.data(), seg.p1, p1);
      EXPECT_NEAR(0.5 * (p0[0] + p1[0]), w2.centre[k2][0], 1e-15);
      EXPECT_NEAR(0.5 * (p0[2] + p1[2]), w2.centre[k2][1], 1e-15);
      EXPECT_NEAR(seg.sign * (p1[2] - p0[2]), w2.S[k2][0], 1e-15);
      EXPECT_NEAR(-seg.sign * (p1[0] - p0[0]), w2.S[k2][1], 1e-15);
      EXPECT_EQ(seg.upper, w2.S[k2][1] < 0.0);
    }
    EXPECT_EQ(seen.size(), w2.centre.size()); // every 2D face once
  }
}

TEST(WingSection, SweptTaperedTwistedWingSectionsAreTheScaledAirfoil) {
  const Grid g2 = airfoil_grid();
  const Wall2D w2 = wall_2d(g2);
  Planform pf;
  pf.sweep = 0.6, pf.taper = 0.5, pf.dihedral = 0.1, pf.twist_deg = 3.0;
  const Grid g3 = wing_from_airfoil(g2, kSpan, pf);
  const Connectivity conn = build_connectivity(g3);
  const std::vector<double> X = gather_coordinates(g3);
  const std::vector<std::size_t> faces = wall_faces(conn);
  // c_p attached to the material: the 2D face's value on every face of its row
  std::vector<double> cp2(w2.centre.size()), cp3(faces.size());
  for (std::size_t k = 0; k < cp2.size(); ++k) cp2[k] = cp_field(w2.centre[k][0], w2.centre[k][1]);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const int i = conn.cell_index[conn.faces[faces[k]].cell[1]].i;
    cp3[k] = cp2[std::find(w2.i.begin(), w2.i.end(), i) - w2.i.begin()];
  }
  // the 2D section (untwisted, chord 1 scaled): the same code on the constant-section wing
  const Grid flat = wing_from_airfoil(g2, kSpan, Planform{});
  const Connectivity cf = build_connectivity(flat);
  const std::vector<double> Xf = gather_coordinates(flat);
  ASSERT_EQ(wall_faces(cf), faces); // the same topology, the same face numbering
  const WingSection s2 = cut_wing_section(cf, Xf, faces, 0.42);
  const auto r2 = section_reference_point(s2, 0.25);
  const double ref2[2] = {r2[0], r2[2]};
  const SectionLoads<double> L2 = section_loads<double>(s2, Xf.data(), cp3, 0.0, ref2);
  // the 2D reference by hand, from the 2D faces: force over the chord
  double fz = 0.0, fx = 0.0, m = 0.0;
  for (std::size_t k = 0; k < cp2.size(); ++k) {
    fx += cp2[k] * w2.S[k][0], fz += cp2[k] * w2.S[k][1];
    m += cp2[k] * ((w2.centre[k][0] - r2[0]) * w2.S[k][1] - (w2.centre[k][1] - r2[2]) * w2.S[k][0]);
  }
  EXPECT_NEAR(L2.cl, fz / s2.chord, 1e-14);
  EXPECT_NEAR(L2.cd, fx / s2.chord, 1e-14);
  EXPECT_NEAR(L2.cm, -m / (s2.chord * s2.chord), 1e-14);
  EXPECT_GT(std::abs(L2.cl), 0.1); // a field that lifts
  EXPECT_GT(std::abs(L2.cm), 0.01);

  for (double eta : {0.42, 0.8}) { // between k-lines, on one
    SCOPED_TRACE("eta " + std::to_string(eta));
    const WingSection s = cut_wing_section(conn, X, faces, eta);
    const double y = eta, c = pf.chord(y);
    EXPECT_NEAR(s.chord, c * s2.chord, 1e-13);
    const double th0 = pf.twist_deg * M_PI / 180.0;
    EXPECT_NEAR(s.x_le, pf.x_le(y) + c * (std::cos(th0) * s2.x_le + std::sin(th0) * s2.z_le), 1e-13);
    EXPECT_NEAR(s.z_le, pf.z_le(y) + c * (-std::sin(th0) * s2.x_le + std::cos(th0) * s2.z_le), 1e-13);
    EXPECT_NEAR(s.twist_deg, pf.twist_deg, 1e-10);
    ASSERT_EQ(s.segments.size(), s2.segments.size());
    const auto r = section_reference_point(s, 0.25);
    const double ref[2] = {r[0], r[2]};
    const double th = pf.twist_deg * M_PI / 180.0;
    const SectionLoads<double> L = section_loads<double>(s, X.data(), cp3, -th, ref);
    EXPECT_NEAR(L.cl, L2.cl, 1e-13);
    EXPECT_NEAR(L.cd, L2.cd, 1e-13);
    EXPECT_NEAR(L.cm, L2.cm, 1e-13);
    // and at α = 0 the lift of the twisted section is the 2D one at α = θ
    const SectionLoads<double> L0 = section_loads<double>(s, X.data(), cp3, 0.0, ref);
    const SectionLoads<double> L2t = section_loads<double>(s2, Xf.data(), cp3, th, ref2);
    EXPECT_NEAR(L0.cl, L2t.cl, 1e-13);
    EXPECT_GT(std::abs(L0.cl - L.cl), 1e-3); // the twist matters
  }
}

namespace {

// A 2D flow problem at a lifting, non-uniform state, and the same problem
// and state on a multi-layer constant-section wing.
struct TwoProblems {
  FlowProblem<2> p2;
  FlowProblem<3> p3;
  std::vector<double> q2, q3, dq2, dq3;
};

TwoProblems two_problems() {
  FlowSpec f;
  f.mach = 0.7;
  f.alpha_deg = 2.0;
  f.moment_axis = 0.3;
  TwoProblems t;
  const Grid g2 = airfoil_grid();
  t.p2 = make_flow_problem<2>(g2, f);
  t.p3 = make_flow_problem<3>(wing_from_airfoil(g2, kSpan, Planform{}), f);
  // smooth variations about the free stream, a different one for the perturbation
  for (std::size_t c = 0; c < t.p2.conn.cells; ++c) {
    const Point<double> x = cell_centroid(t.p2.conn, c, t.p2.X.data());
    const double a = std::sin(3 * x[0] + 1) * std::exp(-0.1 * (x[0] * x[0] + x[1] * x[1])), b = std::cos(2 * x[1] - x[0]);
    Primitive<double, 2> w = to_primitive<2>(t.p2.scheme.q_inf, t.p2.scheme.gas);
    w.rho *= 1 + 0.05 * a;
    w.p *= 1 + 0.04 * b;
    w.u[0] += 0.05 * b, w.u[1] += 0.03 * a;
    const auto qc = to_conserved<2>(w, t.p2.scheme.gas);
    for (int m = 0; m < 4; ++m) t.q2.push_back(qc[m]), t.dq2.push_back(0.01 * (m + 1) * (a - 0.5 * b));
  }
  t.q3 = test_grids::state_on_wing(t.p2.conn, t.p3.conn, t.q2);
  t.dq3 = test_grids::state_on_wing(t.p2.conn, t.p3.conn, t.dq2);
  return t;
}

// Loads per q∞ and unit reference length and area (the defaults of LoadAxes):
// the forces and moments per unit span themselves, whatever reference
// geometry a flow problem would choose.
template <int D> LoadAxes unit_axes(const FlowProblem<D> &p) {
  LoadAxes a;
  a.alpha = p.axes.alpha;
  a.moment_axis = p.flow.moment_axis;
  a.q_inf = p.axes.q_inf;
  return a;
}

} // namespace

TEST(WingSection, SectionLoadsOfTheFlowCodeEqualThe2DLoads) {
  const TwoProblems t = two_problems();
  const FlowProblem<3> &p = t.p3;
  const LoadAxes ax2 = unit_axes(t.p2);
  const Loads<double> L2 = integrate_loads<2, double>(t.p2.conn, t.p2.scheme, t.p2.geom, t.p2.X.data(), t.q2.data(), ax2);
  const auto sp = surface_pressure<3, double>(p.conn, p.scheme, p.geom, p.X.data(), t.q3.data(), p.axes.q_inf);
  std::vector<std::size_t> faces;
  std::vector<double> cp;
  for (const auto &pt : sp) faces.push_back(pt.face), cp.push_back(pt.cp);
  // the 2D chord is the airfoil's own (not exactly 1 for the closed NACA 0012),
  // and 2D loads are per unit chord about x = moment_axis: compare forces and
  // moments per unit span about the same point
  for (double eta : {0.42, 0.55}) {
    SCOPED_TRACE("eta " + std::to_string(eta));
    const WingSection s = cut_wing_section(p.conn, p.X, faces, eta);
    ASSERT_NEAR(s.x_le, 0.0, 1e-15);
    const double ref[2] = {p.flow.moment_axis, 0.0};
    const SectionLoads<double> L = section_loads<double>(s, p.X.data(), cp, p.axes.alpha, ref);
    EXPECT_NEAR(L.cl * s.chord, L2.CL, 1e-12 * std::abs(L2.CL));
    EXPECT_NEAR(L.cd * s.chord, L2.CD, 1e-11 * std::abs(L2.CL));
    EXPECT_NEAR(L.cm * s.chord * s.chord, L2.CM, 1e-12 * std::abs(L2.CL));
  }

  // first harmonics: pitch about x = 0.3 with a flow perturbation, in phase
  // (dq, dX) and in quadrature (dq, the rate dẊ = dX), against 2D load_tangent
  const MotionMode pitch = parse_mode("pitch", 0.3, 0.75);
  auto rigid = [&](const auto &pr) {
    std::vector<double> dX(pr.X.size());
    for (std::size_t n = 0; n < pr.conn.nodes; ++n) mode_displacement(pitch, pr.conn.dim, &pr.X[3 * n], &dX[3 * n]);
    return dX;
  };
  const std::vector<double> dX2 = rigid(t.p2), dX3 = rigid(p);
  double dref2[3];
  const double ref2[3] = {p.flow.moment_axis, 0.0, 0.0};
  body_point_displacement(pitch, 2, ref2, dref2);
  const auto re2 = load_tangent<2>(t.p2.conn, t.p2.scheme, ax2, t.p2.X, t.q2, &t.dq2, &dX2, nullptr, {}, dref2);
  const auto im2 = load_tangent<2>(t.p2.conn, t.p2.scheme, ax2, t.p2.X, t.q2, &t.dq2, nullptr, &dX2, {});
  const auto re3 = load_tangent<3>(p.conn, p.scheme, p.axes, p.X, t.q3, &t.dq3, &dX3, nullptr, {});
  const auto im3 = load_tangent<3>(p.conn, p.scheme, p.axes, p.X, t.q3, &t.dq3, nullptr, &dX3, {});
  std::vector<std::complex<double>> cp1;
  for (std::size_t k = 0; k < re3.cp.size(); ++k) cp1.emplace_back(re3.cp[k], im3.cp[k]);
  for (double eta : {0.42, 0.55}) {
    SCOPED_TRACE("eta " + std::to_string(eta));
    const WingSection s = cut_wing_section(p.conn, p.X, faces, eta);
    // moment about x = moment_axis in chord units of the 2D airfoil: the
    // section's reference fraction moment_axis / chord
    const double f = p.flow.moment_axis / s.chord;
    double dref[3];
    body_point_displacement(pitch, 3, section_reference_point(s, f).data(), dref);
    const auto H = section_load_harmonic(s, p.X, dX3, dref, cp, cp1, p.axes.alpha, f);
    const double scale = std::abs(re2.CL) + std::abs(im2.CL);
    EXPECT_GT(scale, 0.1);
    EXPECT_NEAR(H.cl.real() * s.chord, re2.CL, 1e-11 * scale);
    EXPECT_NEAR(H.cl.imag() * s.chord, im2.CL, 1e-11 * scale);
    EXPECT_NEAR(H.cd.real() * s.chord, re2.CD, 1e-11 * scale);
    EXPECT_NEAR(H.cd.imag() * s.chord, im2.CD, 1e-11 * scale);
    EXPECT_NEAR(H.cm.real() * s.chord * s.chord, re2.CM, 1e-11 * scale);
    EXPECT_NEAR(H.cm.imag() * s.chord * s.chord, im2.CM, 1e-11 * scale);
  }
}

// The section force per unit span at y is Σ c_p,f N_seg(y), N_seg linear in y
// within a face row (the cut's end points are), so the midpoint rule over
// each row integrates it exactly, and ∫ N_seg dy over a face is its area
// vector's x and z parts (a face with edges at constant y is ruled in y):
// the span integral of c_l c, c_d c is the wing's C_L, C_D × span of
// integrate_loads, to round-off, also with sweep, taper, dihedral and twist.
TEST(WingSection, SpanIntegralOfSectionLoadsIsTheWingLoad) {
  Planform pf;
  pf.sweep = 0.6, pf.taper = 0.5, pf.dihedral = 0.1, pf.twist_deg = 3.0;
  FlowSpec f;
  f.mach = 0.7;
  f.alpha_deg = 2.0;
  const FlowProblem<3> p = make_flow_problem<3>(wing_from_airfoil(airfoil_grid(), kSpan, pf), f);
  std::vector<double> q;
  for (std::size_t c = 0; c < p.conn.cells; ++c) {
    const Point<double> x = cell_centroid(p.conn, c, p.X.data());
    Primitive<double, 3> w = to_primitive<3>(p.scheme.q_inf, p.scheme.gas);
    w.p *= 1 + 0.05 * std::sin(3 * x[0] - x[1]) + 0.03 * std::cos(2 * x[2] + x[1]);
    w.u[2] += 0.04 * std::sin(x[0] + 2 * x[1]);
    const auto qc = to_conserved<3>(w, p.scheme.gas);
    for (int m = 0; m < 5; ++m) q.push_back(qc[m]);
  }
  // per q∞ and unit reference area: the wing's force over its span of 1
  const Loads<double> L = integrate_loads<3, double>(p.conn, p.scheme, p.geom, p.X.data(), q.data(), unit_axes(p));
  const auto sp = surface_pressure<3, double>(p.conn, p.scheme, p.geom, p.X.data(), q.data(), p.axes.q_inf);
  std::vector<std::size_t> faces;
  std::vector<double> cp;
  for (const auto &pt : sp) faces.push_back(pt.face), cp.push_back(pt.cp);
  double cl = 0.0, cd = 0.0;
  for (std::size_t k = 0; k + 1 < kSpan.size(); ++k) {
    const double ym = 0.5 * (kSpan[k] + kSpan[k + 1]), dy = kSpan[k] - kSpan[k + 1];
    const WingSection s = cut_wing_section(p.conn, p.X, faces, ym);
    const double ref[2] = {0.0, 0.0};
    const SectionLoads<double> Ls = section_loads<double>(s, p.X.data(), cp, p.axes.alpha, ref);
    cl += Ls.cl * s.chord * dy, cd += Ls.cd * s.chord * dy;
  }
  EXPECT_GT(std::abs(L.CL), 0.01);
  EXPECT_NEAR(cl, L.CL, 1e-12 * std::abs(L.CL));
  EXPECT_NEAR(cd, L.CD, 1e-12 * std::abs(L.CL));
}

TEST(WingSection, HarmonicAgainstCentralDifferences) {
  Planform pf;
  pf.sweep = 0.5, pf.taper = 0.4, pf.twist_deg = -2.0;
  const Grid g3 = wing_from_airfoil(airfoil_grid(), kSpan, pf);
  const Connectivity conn = build_connectivity(g3);
  const std::vector<double> X = gather_coordinates(g3);
  const std::vector<std::size_t> faces = wall_faces(conn);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> dX(X.size()), cp(faces.size());
  std::vector<std::complex<double>> cp1(faces.size());
  for (auto &v : dX) v = 0.1 * u(rng);
  for (std::size_t k = 0; k < faces.size(); ++k) cp[k] = u(rng), cp1[k] = {u(rng), u(rng)};
  const double dref[3] = {0.3, 0.0, -0.2}, alpha = 0.05, axis = 0.25;
  const WingSection s = cut_wing_section(conn, X, faces, 0.6);
  const auto H = section_load_harmonic(s, X, dX, dref, cp, cp1, alpha, axis);
  const auto r = section_reference_point(s, axis);
  auto loads = [&](double e, bool quadrature) {
    std::vector<double> Xe(X), ce(cp);
    if (!quadrature)
      for (std::size_t i = 0; i < X.size(); ++i) Xe[i] += e * dX[i];
    for (std::size_t k = 0; k < cp.size(); ++k) ce[k] += e * (quadrature ? cp1[k].imag() : cp1[k].real());
    const double ref[2] = {r[0] + (quadrature ? 0.0 : e * dref[0]), r[2] + (quadrature ? 0.0 : e * dref[2])};
    return section_loads<double>(s, Xe.data(), ce, alpha, ref);
  };
  const double e = 1e-5;
  for (bool quad : {false, true}) {
    const auto p = loads(e, quad), m = loads(-e, quad);
    const double cl = (p.cl - m.cl) / (2 * e), cd = (p.cd - m.cd) / (2 * e), cm = (p.cm - m.cm) / (2 * e);
    // at most cubic in the direction (c_p × arm × normal): the central
    // difference is off by e²/6 times the third derivative, ~1e-11 here
    EXPECT_NEAR(quad ? H.cl.imag() : H.cl.real(), cl, 1e-9 * (1 + std::abs(cl)));
    EXPECT_NEAR(quad ? H.cd.imag() : H.cd.real(), cd, 1e-9 * (1 + std::abs(cd)));
    EXPECT_NEAR(quad ? H.cm.imag() : H.cm.real(), cm, 1e-9 * (1 + std::abs(cm)));
    EXPECT_GT(std::abs(cl), 1e-2);
  }
}

TEST(WingSection, BadStationsAreRefusedNamingEta) {
  const Grid g3 = wing_from_airfoil(airfoil_grid(), kSpan, Planform{});
  const Connectivity conn = build_connectivity(g3);
  const std::vector<double> X = gather_coordinates(g3);
  const auto faces = wall_faces(conn);
  for (double eta : {-0.1, 1.2, std::nan("")}) {
    try {
      cut_wing_section(conn, X, faces, eta);
      ADD_FAILURE() << "eta " << eta << " accepted";
    } catch (const std::runtime_error &e) {
      EXPECT_NE(std::string(e.what()).find("eta"), std::string::npos) << e.what();
    }
  }
  const Grid g2 = airfoil_grid();
  const Connectivity c2 = build_connectivity(g2);
  EXPECT_THROW(cut_wing_section(c2, gather_coordinates(g2), wall_faces(c2), 0.5), std::runtime_error);
}
