// The generalized aerodynamic forces Q_ij (mesh/mode_kinematics.hpp) on a
// small NACA 0012 C-grid, 2D and its one-layer 3D extrusion, at a lifting,
// non-uniform state (α₀ = 3°, 5 % random cell perturbations):
//  * the rigid-mode identities: with the pitch axis at the moment axis
//    Q_pitch,j = C̃_M of mode j, and Q_plunge,j = δ(C_L cos α + C_D sin α),
//    for the displacement (Re) and the rate (Im) tangents, every mode j;
//  * Q_ij, displacement part, against central differences of the gauge work
//    W_i(ε) = Σ_f (F_f − p∞ S_f)·h̄_i(f; ε) along an explicit nested-frame
//    kinematic map (plunge → pitch → flap → file modes), q = q̄ + εq̃: every
//    pair, file modes included; the rate part against differences along ẋ;
//  * the ambient pressure does no work: at rest at p∞ every Q_ij vanishes;
//    at rest under a uniform p0 ≠ p∞, Q_ij = 0 when i or j is rigid, and
//    between two surface modes Q_ij = −(p0 − p∞) ∂²A/∂ξ_i∂ξ_j / q∞, A the
//    area the wall encloses.
// On wings of several span stations (test_grids::wing_from_airfoil): the
// first two on a swept, tapered wing whose surface modes bend along the
// span; and a constant-section wing carrying the 2D state has the 2D GAF
// matrix (per q∞ × span × chord), every pair, in phase and in quadrature.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "jacobian/motion_sensitivity.hpp"
#include "mesh/grid_factory.hpp"
#include "mesh/mode_kinematics.hpp"
#include "solvers/flow_problem.hpp"
#include "wing_grids_for_tests.hpp"

using namespace sdeu;

namespace {

constexpr double kPitchAxis = 0.3, kHinge = 0.7, kAlpha = 3.0;

template <int D> struct GafCase {
  FlowProblem<D> p;
  std::vector<double> q, dq, dq2; // mean state, two flow directions
  std::vector<MotionMode> modes;  // pitch, plunge, flap, two surface modes
  std::vector<std::vector<double>> dX;
  std::vector<std::size_t> faces;
  GafWeights w;
  double p_inf;
};

// two smooth surface modes in (x, up), none along the span
void surface_mode(int which, const double *x, double up, double *d) {
  d[0] = which == 0 ? 0.05 * std::sin(M_PI * x[0]) : 0.02 * x[0];
  d[1] = which == 0 ? 0.3 * x[0] * x[0] - 0.1 * std::cos(2 * M_PI * x[0]) : 0.2 * std::sin(3 * x[0]) + 0.4 * up;
}

// `bend`: the 3D modes vary along the span as (1 + bend·y), a bending-like
// shape (0: the same shape at every station)
template <int D> std::string write_mode_file(const FlowProblem<D> &p, int which, double bend) {
  const int up = up_axis<D>();
  const std::string path = ::testing::TempDir() + "gaf_mode" + std::to_string(which) + "_" + std::to_string(D) + "d_" +
                           std::to_string(p.conn.nodes) + "_" + std::to_string(bend) + ".txt";
  FILE *f = std::fopen(path.c_str(), "w");
  for (int n : wall_nodes(p.conn)) {
    const double *x = &p.X[3 * n];
    double d[2];
    surface_mode(which, x, x[up], d);
    if (D == 3) d[0] *= 1 + bend * x[1], d[1] *= 1 + bend * x[1];
    if (D == 2) std::fprintf(f, "%.17g %.17g %.17g %.17g\n", x[0], x[1], d[0], d[1]);
    else std::fprintf(f, "%.17g %.17g %.17g %.17g 0 %.17g\n", x[0], x[1], x[2], d[0], d[1]);
  }
  std::fclose(f);
  return path;
}

template <int D> State<double, D> rest_state(double p, const Gas &gas) {
  Primitive<double, D> w;
  w.rho = 1.0;
  for (int d = 0; d < D; ++d) w.u[d] = 0.0;
  w.p = p;
  return to_conserved<D>(w, gas);
}

GridSpec case_grid_spec() {
  GridSpec g;
  g.ni = 60;
  g.ni_wake = 10;
  g.nj = 10;
  return g;
}

// The NACA 0012 case: 2D, its one-layer extrusion (D = 3), or on `wing` (a
// 3D grid made from the same airfoil grid) with modes varying by `bend`.
template <int D> GafCase<D> make_case(const Grid *wing = nullptr, double bend = 0.0) {
  GridSpec g = case_grid_spec();
  if (D == 3) g.extrude = 0.5;
  FlowSpec f;
  f.mach = 0.7;
  f.alpha_deg = kAlpha;
  f.moment_axis = kPitchAxis;
  // the unit chord and (3D) the depth as reference, as the kinematics below
  // take the axes in x (the wall's x-extent is the NACA 0012's 1.0089)
  f.ref_chord = 1.0;
  if (D == 3) f.ref_area = wing ? 1.0 : 0.5; // the test wing: span 1 x chord 1
  GafCase<D> c;
  c.p = make_flow_problem<D>(wing ? *wing : make_grid(g), f);
  c.p_inf = pressure<D>(c.p.scheme.q_inf, c.p.scheme.gas);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr int NV = D + 2;
  for (std::size_t i = 0; i < c.p.conn.cells; ++i) {
    Primitive<double, D> w = to_primitive<D>(c.p.scheme.q_inf, c.p.scheme.gas);
    w.rho *= 1 + 0.05 * u(rng);
    w.p *= 1 + 0.05 * u(rng);
    for (int d = 0; d < D; ++d) w.u[d] += 0.05 * u(rng);
    const auto qc = to_conserved<D>(w, c.p.scheme.gas);
    for (int m = 0; m < NV; ++m) c.q.push_back(qc[m]);
  }
  for (std::size_t i = 0; i < c.q.size(); ++i) c.dq.push_back(0.01 * u(rng)), c.dq2.push_back(0.01 * u(rng));
  const std::vector<std::string> names = {"pitch", "plunge", "flap", "file:" + write_mode_file(c.p, 0, bend),
                                          "file:" + write_mode_file(c.p, 1, bend)};
  for (const auto &name : names) c.modes.push_back(parse_mode(name, kPitchAxis, kHinge));
  c.dX = grid_perturbations(c.p.conn, c.p.X, c.modes, DeformationOptions{});
  for (const auto &pt : surface_pressure<D, double>(c.p.conn, c.p.scheme, c.p.geom, c.p.X.data(), c.q.data(), 1.0))
    c.faces.push_back(pt.face);
  c.w = gaf_weights(c.p.conn, c.p.X, c.modes, c.faces);
  return c;
}

// The displacement tangent of mode j (C_M's reference point and the
// virtual displacements moving with the body) and the rate tangent.
template <int D> LoadTangent<D> displacement_tangent(const GafCase<D> &c, std::size_t j, const std::vector<double> *dq) {
  double dref[3];
  const double ref[3] = {c.p.axes.moment_axis, 0.0, 0.0};
  body_point_displacement(c.modes[j], D, ref, dref);
  return load_tangent<D>(c.p.conn, c.p.scheme, c.p.axes, c.p.X, c.q, dq, &c.dX[j], nullptr, c.w.h, dref, &c.w.H[j]);
}
template <int D> LoadTangent<D> rate_tangent(const GafCase<D> &c, std::size_t j, const std::vector<double> *dq) {
  return load_tangent<D>(c.p.conn, c.p.scheme, c.p.axes, c.p.X, c.q, dq, nullptr, &c.dX[j], c.w.h);
}

// Gauge work Σ_f (F_f − p∞ S_f)·h_f / (q∞ A) on grid X moving at Xdot, per-face weights h.
template <int D>
double gauge_work(const GafCase<D> &c, const std::vector<double> &X, const std::vector<double> *Xdot,
                  const std::vector<double> &q, const std::vector<double> &h) {
  const Geometry<double> g = compute_geometry<double>(c.p.conn, X.data(), Xdot ? Xdot->data() : nullptr, true);
  double W = 0.0;
  for (std::size_t k = 0; k < c.faces.size(); ++k) {
    const Vector<double, D> F = wall_force<D, double>(c.p.scheme, c.p.conn.faces[c.faces[k]], g, c.faces[k], q.data());
    for (int d = 0; d < D; ++d) W += (F[d] - c.p_inf * g.area[c.faces[k]][d]) * h[D * k + d];
  }
  return W / (c.p.axes.q_inf * c.p.axes.ref_area * c.p.axes.ref_chord);
}

// The body moved to amplitude e in mode j along the nested-frame map
//   x = plunge ∘ pitch ∘ flap ∘ (x0 + Σ ξ_k φ_k),
// (wall nodes; the rest do not enter the wall loads) and the virtual
// displacement ∂x/∂ξ_i there, as means over each wall face's nodes.
template <int D>
void moved_body(const GafCase<D> &c, std::size_t i, std::size_t j, double e, std::vector<double> *X,
                std::vector<double> *h) {
  const int up = up_axis<D>();
  *X = c.p.X;
  std::vector<double> v(c.p.X.size(), 0.0);
  auto is = [&](std::size_t m, ModeKind k) { return c.modes[m].kind == k; };
  for (int n : wall_nodes(c.p.conn)) {
    const double *x0 = &c.p.X[3 * n];
    double y[3] = {x0[0], x0[1], x0[2]}, vi[3] = {0, 0, 0}, phi[3];
    if (is(j, ModeKind::File)) {
      mode_displacement(c.modes[j], D, x0, phi);
      for (int a = 0; a < 3; ++a) y[a] += e * phi[a];
    }
    if (is(i, ModeKind::File)) {
      mode_displacement(c.modes[i], D, x0, phi);
      for (int a = 0; a < 3; ++a) vi[a] = phi[a];
    }
    if (x0[0] > kHinge) { // flap: ũp += −β (x − x_h), a shear of the body as the surface modes left it
      const double beta = is(j, ModeKind::Flap) ? e : 0.0;
      const double dvi = is(i, ModeKind::Flap) ? -(y[0] - kHinge) : 0.0;
      vi[up] += -beta * vi[0] + dvi;
      y[up] += -beta * (y[0] - kHinge);
    }
    { // pitch: nose-up rotation about (x_p, 0)
      const double th = is(j, ModeKind::Pitch) ? e : 0.0, ct = std::cos(th), st = std::sin(th);
      const double rx = y[0] - kPitchAxis, ru = y[up];
      const double vx = vi[0], vu = vi[up];
      y[0] = kPitchAxis + ct * rx + st * ru, y[up] = -st * rx + ct * ru;
      vi[0] = ct * vx + st * vu, vi[up] = -st * vx + ct * vu;
      if (is(i, ModeKind::Pitch)) vi[0] += -st * rx + ct * ru, vi[up] += -ct * rx - st * ru;
    }
    if (is(j, ModeKind::Plunge)) y[up] += e;
    if (is(i, ModeKind::Plunge)) vi[up] += 1.0;
    for (int a = 0; a < 3; ++a) (*X)[3 * n + a] = y[a], v[3 * n + a] = vi[a];
  }
  const int nn = c.p.conn.face_nodes();
  h->assign(D * c.faces.size(), 0.0);
  for (std::size_t k = 0; k < c.faces.size(); ++k)
    for (int a = 0; a < nn; ++a)
      for (int d = 0; d < D; ++d) (*h)[D * k + d] += v[3 * c.p.conn.faces[c.faces[k]].node[a] + d] / nn;
}

std::vector<double> axpy(const std::vector<double> &x, double a, const std::vector<double> &y) {
  std::vector<double> z(x);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] += a * y[i];
  return z;
}

template <class T> class GeneralizedForce : public ::testing::Test {};
using Dims = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(GeneralizedForce, Dims);

template <int D> void check_rigid_mode_identities(const GafCase<D> &c) {
  const double ca = std::cos(c.p.axes.alpha), sa = std::sin(c.p.axes.alpha);
  for (std::size_t j = 0; j < c.modes.size(); ++j)
    for (int part = 0; part < 2; ++part) {
      const LoadTangent<D> t = part == 0 ? displacement_tangent(c, j, &c.dq) : rate_tangent(c, j, &c.dq2);
      const double up_force = t.CL * ca + t.CD * sa;
      const std::string what = c.modes[j].name + (part == 0 ? " Re" : " Im");
      EXPECT_NEAR(t.generalized_force[0], t.CM, 1e-10 * (1 + std::abs(t.CM))) << what;
      EXPECT_NEAR(t.generalized_force[1], up_force, 1e-10 * (1 + std::abs(up_force))) << what;
    }
}

template <int D> void check_gauge_work_tangent(const GafCase<D> &c) {
  const double e = 1e-6;
  for (std::size_t j = 0; j < c.modes.size(); ++j) {
    const LoadTangent<D> t = displacement_tangent(c, j, &c.dq), r = rate_tangent(c, j, &c.dq2);
    for (std::size_t i = 0; i < c.modes.size(); ++i) {
      std::vector<double> Xp, Xm, hp, hm;
      moved_body(c, i, j, e, &Xp, &hp);
      moved_body(c, i, j, -e, &Xm, &hm);
      const double fd = (gauge_work(c, Xp, nullptr, axpy(c.q, e, c.dq), hp) -
                         gauge_work(c, Xm, nullptr, axpy(c.q, -e, c.dq), hm)) / (2 * e);
      const std::string what = "Q_" + c.modes[i].name + "," + c.modes[j].name;
      EXPECT_NEAR(t.generalized_force[i], fd, 1e-7 * (1 + std::abs(fd))) << what;
      // the map's virtual displacement at ε = 0 is the weight the solver uses
      std::vector<double> X0, h0;
      moved_body(c, i, j, 0.0, &X0, &h0);
      for (std::size_t k = 0; k < h0.size(); ++k) ASSERT_NEAR(h0[k], c.w.h[i][k], 1e-15) << what;
      // rate part: the grid at rest moving at ẋ = ±ε x̃_j, weights fixed
      const std::vector<double> zero(c.p.X.size(), 0.0), vp = axpy(zero, e, c.dX[j]), vm = axpy(zero, -e, c.dX[j]);
      const double fr = (gauge_work(c, c.p.X, &vp, axpy(c.q, e, c.dq2), c.w.h[i]) -
                         gauge_work(c, c.p.X, &vm, axpy(c.q, -e, c.dq2), c.w.h[i])) / (2 * e);
      EXPECT_NEAR(r.generalized_force[i], fr, 1e-7 * (1 + std::abs(fr))) << what << " (rate)";
    }
  }
}

TYPED_TEST(GeneralizedForce, RigidModeIdentities) { check_rigid_mode_identities(make_case<TypeParam::value>()); }

TYPED_TEST(GeneralizedForce, TangentOfTheGaugeWorkAlongTheKinematics) {
  check_gauge_work_tangent(make_case<TypeParam::value>());
}

TYPED_TEST(GeneralizedForce, AmbientPressureDoesNoWork) {
  constexpr int D = TypeParam::value;
  GafCase<D> c = make_case<D>();
  const std::size_t nm = c.modes.size();
  auto Q = [&](std::size_t i, std::size_t j) { return displacement_tangent(c, j, nullptr).generalized_force[i]; };
  auto rigid = [&](std::size_t m) { return c.modes[m].kind == ModeKind::Pitch || c.modes[m].kind == ModeKind::Plunge; };
  // at rest at p∞ the wall load is p∞ S_f: no gauge load, no work in any mode
  c.q = uniform_state<D>(c.p.conn, rest_state<D>(c.p_inf, c.p.scheme.gas));
  for (std::size_t j = 0; j < nm; ++j)
    for (std::size_t i = 0; i < nm; ++i) EXPECT_NEAR(Q(i, j), 0.0, 1e-13) << c.modes[i].name << ", " << c.modes[j].name;
  // a uniform overpressure p0 − p∞ does work only through the enclosed area
  const double p0 = 1.5 * c.p_inf, scale = (p0 - c.p_inf) / (c.p.axes.q_inf * c.p.axes.ref_area * c.p.axes.ref_chord);
  c.q = uniform_state<D>(c.p.conn, rest_state<D>(p0, c.p.scheme.gas));
  for (std::size_t j = 0; j < nm; ++j)
    for (std::size_t i = 0; i < nm; ++i)
      if (rigid(i) || rigid(j)) {
        EXPECT_NEAR(Q(i, j), 0.0, 1e-13 * scale) << c.modes[i].name << ", " << c.modes[j].name;
      }
  // the area the wall encloses in the chord–up plane, −½ Σ_f S_f·x_f (S_f
  // into the body; in 3D per unit span of the extrusion), is quadratic in
  // the two surface modes' amplitudes: central differences are exact
  auto area = [&](double a, double b) {
    const std::vector<double> X = axpy(axpy(c.p.X, a, c.dX[3]), b, c.dX[4]);
    const Geometry<double> g = compute_geometry<double>(c.p.conn, X.data(), nullptr, true);
    const int nn = c.p.conn.face_nodes();
    double A = 0.0;
    for (std::size_t fi : c.faces)
      for (int d : {0, up_axis<D>()}) {
        double xc = 0.0;
        for (int n = 0; n < nn; ++n) xc += X[3 * c.p.conn.faces[fi].node[n] + d] / nn;
        A -= 0.5 * g.area[fi][d] * xc;
      }
    return A / (c.p.axes.ref_area / c.p.axes.ref_chord); // per unit span
  };
  EXPECT_NEAR(area(0, 0), 0.0822, 0.002); // NACA 0012: 0.685 t c²
  const double h = 0.01;
  const double d2 = (area(h, h) - area(h, -h) - area(-h, h) + area(-h, -h)) / (4 * h * h);
  EXPECT_GT(std::abs(d2), 5e-4); // not 0 = 0
  EXPECT_NEAR(Q(3, 4), -(p0 - c.p_inf) / c.p.axes.q_inf * d2, 1e-10) << "Q_file0,file1";
  EXPECT_NEAR(Q(4, 3), Q(3, 4), 1e-12);
}

// A wing of several span stations (test_grids::wing_from_airfoil): swept,
// tapered, with dihedral, its surface modes bending along the span (the
// shapes × (1 + 0.8 y)): the rigid-mode identities and the tangent of the
// gauge work along the nested kinematics hold as on the extrusion.
TEST(GeneralizedForceWing, SweptTaperedWingWithSpanwiseModes) {
  test_grids::Planform pf;
  pf.sweep = 0.6, pf.taper = 0.4, pf.dihedral = 0.05;
  const Grid wing = test_grids::wing_from_airfoil(make_grid(case_grid_spec()), test_grids::uneven_span(), pf);
  const GafCase<3> c = make_case<3>(&wing, 0.8);
  check_rigid_mode_identities(c);
  check_gauge_work_tangent(c);
}

// A constant-section wing of unevenly spaced stations carrying the 2D state
// and the 2D modes: per q∞ × span × chord its GAF matrix is the 2D one (per
// q∞ × chord), in phase and in quadrature, every pair: 3D GAF = 2D GAF × span.
TEST(GeneralizedForceWing, ConstantSectionWingHasThe2DMatrix) {
  const GafCase<2> c2 = make_case<2>();
  const Grid wing = test_grids::wing_from_airfoil(make_grid(case_grid_spec()), test_grids::uneven_span());
  GafCase<3> c3 = make_case<3>(&wing, 0.0);
  // the reference area of this wing: span 1 × chord 1 (per q∞ × span × chord)
  c3.q = test_grids::state_on_wing(c2.p.conn, c3.p.conn, c2.q);
  c3.dq = test_grids::state_on_wing(c2.p.conn, c3.p.conn, c2.dq);
  c3.dq2 = test_grids::state_on_wing(c2.p.conn, c3.p.conn, c2.dq2);
  ASSERT_EQ(c3.faces.size(), 4 * c2.faces.size());
  double largest = 0.0;
  for (std::size_t j = 0; j < c2.modes.size(); ++j)
    for (int part = 0; part < 2; ++part) {
      const LoadTangent<2> t2 = part == 0 ? displacement_tangent(c2, j, &c2.dq) : rate_tangent(c2, j, &c2.dq2);
      const LoadTangent<3> t3 = part == 0 ? displacement_tangent(c3, j, &c3.dq) : rate_tangent(c3, j, &c3.dq2);
      const std::string what = c2.modes[j].name + (part == 0 ? " Re" : " Im");
      EXPECT_NEAR(t3.CL, t2.CL, 1e-12 * (1 + std::abs(t2.CL))) << what;
      EXPECT_NEAR(t3.CM, t2.CM, 1e-12 * (1 + std::abs(t2.CM))) << what;
      for (std::size_t i = 0; i < c2.modes.size(); ++i) {
        const double q2 = t2.generalized_force[i];
        largest = std::max(largest, std::abs(q2));
        EXPECT_NEAR(t3.generalized_force[i], q2, 1e-12 * (1 + std::abs(q2))) << "Q_" << c2.modes[i].name << "," << what;
      }
    }
  EXPECT_GT(largest, 0.1); // loads that are there
}

} // namespace
