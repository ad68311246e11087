// Grid-motion sensitivities (the motion source of the frequency domain and
// the load linearisation) against central finite differences of the
// residual, the volumes and the loads on displaced and moving grids; and the
// linearised geometric conservation law: a free stream is not disturbed by
// any grid perturbation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grids3d_for_tests.hpp"
#include "grids_for_tests.hpp"
#include "jacobian/motion_sensitivity.hpp"
#include "physics/flow_conditions.hpp"
#include "mesh/motion_modes.hpp"

using namespace sdeu;

namespace {

struct MotionCase {
  Grid grid;
  Connectivity conn;
  std::vector<double> X, q;
  Scheme<2> s;
  LoadAxes axes;
};

MotionCase make_setup(unsigned seed) {
  MotionCase c;
  c.grid = test_grids::curved_box(14, 2.0, 0.15);
  c.grid.patches[0].kind = BoundaryKind::Wall;
  c.conn = build_connectivity(c.grid);
  c.X = gather_coordinates(c.grid);
  c.s.q_inf = free_stream_state<2>(0.7, 0.03, 0.0, c.s.gas);
  set_limiter_scale<2>(c.s, c.conn, c.X, 1.0);
  c.axes.q_inf = 0.5 * 0.49;
  c.axes.alpha = 0.03;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  c.q.resize(c.conn.cells * 4);
  for (std::size_t i = 0; i < c.conn.cells; ++i) {
    Primitive<double, 2> w = to_primitive<2>(c.s.q_inf, c.s.gas);
    w.rho *= 1 + 0.05 * u(rng);
    w.p *= 1 + 0.05 * u(rng);
    w.u[0] += 0.05 * u(rng);
    w.u[1] += 0.05 * u(rng);
    const auto qc = to_conserved<2>(w, c.s.gas);
    for (int m = 0; m < 4; ++m) c.q[4 * i + m] = qc[m];
  }
  return c;
}

std::vector<double> residual_at(const MotionCase &c, const std::vector<double> &X, const std::vector<double> *Xdot) {
  const auto g = compute_geometry(c.conn, X.data(), Xdot ? Xdot->data() : nullptr);
  std::vector<double> R(c.q.size());
  residual<2>(c.conn, c.s, g, c.q.data(), R.data());
  return R;
}

double rel_error(const std::vector<double> &a, const std::vector<double> &b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) num += std::pow(a[i] - b[i], 2), den += b[i] * b[i];
  return std::sqrt(num / den);
}

std::vector<double> axpy(const std::vector<double> &x, double a, const std::vector<double> &y) {
  std::vector<double> z(x);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] += a * y[i];
  return z;
}

// A 3D grid with a rough state about a free stream at Mach `mach`.
struct Case3 {
  Connectivity conn;
  std::vector<double> X, q;
  Scheme<3> s;
};
Case3 make_case_3d(const Grid &g3, double mach, unsigned seed) {
  Case3 c;
  c.conn = build_connectivity(g3);
  c.X = gather_coordinates(g3);
  c.s.q_inf = free_stream_state<3>(mach, 0.03, 0.02, c.s.gas);
  set_limiter_scale<3>(c.s, c.conn, c.X, 1.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  c.q.resize(c.conn.cells * 5);
  for (std::size_t i = 0; i < c.conn.cells; ++i)
    for (int m = 0; m < 5; ++m)
      c.q[5 * i + m] = c.s.q_inf[m] * (1 + 0.05 * u(rng)) + (m > 0 && m < 4 ? 0.03 * u(rng) : 0.0);
  return c;
}

// A 3D motion source against central differences of the residual along the
// grid perturbation d: ∂R/∂x·d and ∂R/∂ẋ·d, and (∂V/∂x·d) q̄.
void expect_motion_source_3d(const Connectivity &conn, const Scheme<3> &s, const std::vector<double> &X,
                             const std::vector<double> &q, const std::vector<double> &d, const MotionSource &S,
                             const std::string &what) {
  auto R = [&](const std::vector<double> &Xa, const std::vector<double> *Xdot) {
    const auto g = compute_geometry(conn, Xa.data(), Xdot ? Xdot->data() : nullptr);
    std::vector<double> r(q.size());
    residual<3>(conn, s, g, q.data(), r.data());
    return r;
  };
  const double e = 1e-6;
  std::vector<double> fd(q.size());
  const auto Xp = axpy(X, e, d), Xm = axpy(X, -e, d);
  const auto Rp = R(Xp, nullptr), Rm = R(Xm, nullptr);
  for (std::size_t i = 0; i < fd.size(); ++i) fd[i] = (Rp[i] - Rm[i]) / (2 * e);
  EXPECT_LT(rel_error(S.dR_dx, fd), 1e-7) << what;
  const std::vector<double> zero(X.size(), 0.0), vp = axpy(zero, e, d), vm = axpy(zero, -e, d);
  const auto Sp = R(X, &vp), Sm = R(X, &vm);
  for (std::size_t i = 0; i < fd.size(); ++i) fd[i] = (Sp[i] - Sm[i]) / (2 * e);
  EXPECT_LT(rel_error(S.dR_dxdot, fd), 1e-7) << what;
  for (std::size_t cell = 0; cell < conn.cells; ++cell) {
    const double dV = (cell_volume(conn, cell, Xp.data()) - cell_volume(conn, cell, Xm.data())) / (2 * e);
    for (int k = 0; k < 5; ++k) fd[5 * cell + k] = dV * q[5 * cell + k];
  }
  EXPECT_LT(rel_error(S.dV_q, fd), 1e-7) << what;
}

} // namespace

TEST(MotionSource, MatchesFiniteDifferences) {
  for (bool vortex : {false, true}) {
  MotionCase c = make_setup(1);
  if (vortex) { // Γ moves with the wall: the motion source carries u·Γ̃ (vortex_coupling.hpp)
    FlowSpec f;
    f.mach = 0.7;
    f.alpha_deg = 0.03 * 180.0 / M_PI;
    set_farfield_vortex<2>(c.s, c.conn, c.X, f);
  }
  for (const char *name : {"pitch", "plunge", "flap"}) {
    const MotionMode m = parse_mode(name, 0.3, 0.5);
    const std::vector<double> dX = grid_perturbation(c.conn, c.X, m, DeformationOptions{});
    const MotionSource S = motion_source<2>(c.conn, c.s, c.X, c.q, dX);
    const double e = 1e-6;
    // ∂R/∂x·x̃
    std::vector<double> fd(c.q.size());
    const auto Rp = residual_at(c, axpy(c.X, e, dX), nullptr), Rm = residual_at(c, axpy(c.X, -e, dX), nullptr);
    for (std::size_t i = 0; i < fd.size(); ++i) fd[i] = (Rp[i] - Rm[i]) / (2 * e);
    EXPECT_LT(rel_error(S.dR_dx, fd), 1e-7) << name;
    // ∂R/∂ẋ·x̃
    const std::vector<double> zero(c.X.size(), 0.0), vp = axpy(zero, e, dX), vm = axpy(zero, -e, dX);
    const auto Sp = residual_at(c, c.X, &vp), Sm = residual_at(c, c.X, &vm);
    for (std::size_t i = 0; i < fd.size(); ++i) fd[i] = (Sp[i] - Sm[i]) / (2 * e);
    EXPECT_LT(rel_error(S.dR_dxdot, fd), 1e-7) << name;
    // (∂V/∂x·x̃) q̄
    const auto Xp = axpy(c.X, e, dX), Xm = axpy(c.X, -e, dX);
    for (std::size_t cell = 0; cell < c.conn.cells; ++cell) {
      const double dV = (cell_volume(c.conn, cell, Xp.data()) - cell_volume(c.conn, cell, Xm.data())) / (2 * e);
      for (int k = 0; k < 4; ++k) fd[4 * cell + k] = dV * c.q[4 * cell + k];
    }
    EXPECT_LT(rel_error(S.dV_q, fd), 1e-7) << name;
  }
  }
}

// The motion sources of several modes from one pass are those of each mode
// alone, and in 3D (any grid perturbation, here random, moves every face)
// they match finite differences of the residual too.
TEST(MotionSource, AllModesInOnePassAndIn3D) {
  const MotionCase c = make_setup(4);
  std::vector<std::vector<double>> dX;
  for (const char *name : {"pitch", "plunge", "flap"})
    dX.push_back(grid_perturbation(c.conn, c.X, parse_mode(name, 0.3, 0.5), DeformationOptions{}));
  const std::vector<MotionSource> all = motion_sources<2>(c.conn, c.s, c.X, c.q, dX);
  ASSERT_EQ(all.size(), dX.size());
  for (std::size_t j = 0; j < dX.size(); ++j) {
    const MotionSource one = motion_source<2>(c.conn, c.s, c.X, c.q, dX[j]);
    EXPECT_LT(rel_error(all[j].dR_dx, one.dR_dx), 1e-14) << j;
    EXPECT_LT(rel_error(all[j].dR_dxdot, one.dR_dxdot), 1e-14) << j;
    EXPECT_LT(rel_error(all[j].dV_q, one.dV_q), 1e-14) << j;
  }

  Grid g3 = test_grids::extrude(test_grids::curved_box(8, 2.0, 0.15), 0.7);
  for (auto &p : g3.patches)
    if (p.kind == BoundaryKind::Symmetry) p.kind = BoundaryKind::FarField;
  g3.patches[2].kind = BoundaryKind::Wall;
  const Case3 c3 = make_case_3d(g3, 0.7, 5);
  const Connectivity &conn = c3.conn;
  const std::vector<double> &X = c3.X, &q = c3.q;
  const Scheme<3> &s = c3.s;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> d(X.size());
  for (auto &v : d) v = 0.01 * u(rng);
  expect_motion_source_3d(conn, s, X, q, d, motion_sources<3>(conn, s, X, q, {d})[0], "extruded box, random");
}

// The genuinely 3D grid (test_grids::warped_c_wing: twisted, warped, no
// planar face; wall, wake cut, far field, symmetry planes at both ends):
// the motion sources of pitch, plunge and a smooth field moving every node
// in all three directions, and the load linearization along q, x and ẋ,
// against central differences.
TEST(MotionSource, WarpedWingIn3D) {
  const Case3 c3 = make_case_3d(test_grids::warped_c_wing(), 0.75, 7);
  const Connectivity &conn = c3.conn;
  const std::vector<double> &X = c3.X, &q = c3.q;
  const Scheme<3> &s = c3.s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::vector<double>> dX;
  for (const char *name : {"pitch", "plunge"})
    dX.push_back(grid_perturbation(conn, X, parse_mode(name, 0.3, 0.5), DeformationOptions{}));
  std::vector<double> smooth(X.size()); // a function of position: the wake cut's twin nodes move alike
  for (std::size_t n = 0; n < conn.nodes; ++n)
    for (int d = 0; d < 3; ++d)
      smooth[3 * n + d] = 0.01 * std::sin(1.3 * X[3 * n] + 0.7 * d) * std::cos(2.1 * X[3 * n + 1] - X[3 * n + 2] + d);
  dX.push_back(smooth);
  const std::vector<MotionSource> all = motion_sources<3>(conn, s, X, q, dX);
  for (std::size_t j = 0; j < dX.size(); ++j)
    expect_motion_source_3d(conn, s, X, q, dX[j], all[j], j == 0 ? "pitch" : j == 1 ? "plunge" : "smooth field");
  const double e = 1e-6;

  // loads: C_L, C_D, C_M per span × chord, along δq, δx and δẋ
  LoadAxes axes;
  axes.q_inf = 0.5 * 0.75 * 0.75;
  axes.alpha = 0.03;
  axes.moment_axis = 0.3;
  axes.ref_area = 0.6; // span 0.6 x chord 1
  axes.ref_chord = 1.0;
  std::vector<double> dq(q.size());
  for (auto &x : dq) x = 0.01 * u(rng);
  auto loads = [&](const std::vector<double> &qa, const std::vector<double> &Xa, const std::vector<double> *Xdot) {
    const auto g = compute_geometry(conn, Xa.data(), Xdot ? Xdot->data() : nullptr);
    return integrate_loads<3, double>(conn, s, g, Xa.data(), qa.data(), axes);
  };
  const auto expect_tangent = [&](const LoadTangent<3> &t, const Loads<double> &Lp, const Loads<double> &Lm,
                                  const char *what) {
    const double fd[3] = {(Lp.CL - Lm.CL) / (2 * e), (Lp.CD - Lm.CD) / (2 * e), (Lp.CM - Lm.CM) / (2 * e)};
    EXPECT_NEAR(t.CL, fd[0], 1e-7 * (1 + std::abs(fd[0]))) << what;
    EXPECT_NEAR(t.CD, fd[1], 1e-7 * (1 + std::abs(fd[1]))) << what;
    EXPECT_NEAR(t.CM, fd[2], 1e-7 * (1 + std::abs(fd[2]))) << what;
    EXPECT_GT(std::abs(t.CL), 1e-4) << what; // not trivially zero
  };
  const std::vector<std::vector<double>> none;
  const std::vector<double> &dx = dX[0], zero(X.size(), 0.0), vp = axpy(zero, e, dx), vm = axpy(zero, -e, dx);
  expect_tangent(load_tangent<3>(conn, s, axes, X, q, &dq, nullptr, nullptr, none), loads(axpy(q, e, dq), X, nullptr),
                 loads(axpy(q, -e, dq), X, nullptr), "along q");
  expect_tangent(load_tangent<3>(conn, s, axes, X, q, nullptr, &dx, nullptr, none), loads(q, axpy(X, e, dx), nullptr),
                 loads(q, axpy(X, -e, dx), nullptr), "along x");
  expect_tangent(load_tangent<3>(conn, s, axes, X, q, nullptr, nullptr, &dx, none), loads(q, X, &vp),
                 loads(q, X, &vm), "along xdot");
}

TEST(MotionSource, FreeStreamIsNotDisturbedByGridMotion) {
  MotionCase c = make_setup(2);
  c.grid.patches[0].kind = BoundaryKind::FarField; // no wall: a free stream everywhere
  c.conn = build_connectivity(c.grid);
  const auto q = uniform_state<2>(c.conn, c.s.q_inf);
  for (const char *name : {"pitch", "plunge"}) {
    DeformationOptions rigid;
    rigid.kind = Deformation::Rigid;
    const std::vector<double> dX = grid_perturbation(c.conn, c.X, parse_mode(name, 0.25, 0.75), rigid);
    const MotionSource S = motion_source<2>(c.conn, c.s, c.X, q, dX);
    double scale = 0.0, dx = 0.0, dt = 0.0;
    for (std::size_t i = 0; i < S.dR_dx.size(); ++i) {
      scale = std::max(scale, std::abs(S.dR_dxdot[i]));
      dx = std::max(dx, std::abs(S.dR_dx[i]));
      dt = std::max(dt, std::abs(S.dR_dxdot[i] + S.dV_q[i]));
    }
    EXPECT_LT(dx, 1e-13) << name;                 // perturbed metrics still close: Σ S̃_f = 0
    EXPECT_LT(dt, 1e-13 * (1 + scale)) << name;   // linearised GCL: Σ x̃_f·S̄_f = Ṽ
  }
}

// 3D, non-planar faces (the jittered multi-layer block, a wall on j-min):
// the motion source against central differences of the residual along a
// smooth twisting deformation, and (no wall) the lfd motion source
// b = −[∂R/∂x·x̃ + iω(∂R/∂ẋ·x̃ + (∂V/∂x·x̃)q̄)] of a uniform flow is zero:
// the exact bilinear-face grid flux makes the linearised GCL exact.
TEST(MotionSource, NonPlanar3DGrid) {
  Grid grid = test_grids::twisted_block(5, 4, 4);
  grid.patches[0].kind = BoundaryKind::Wall;
  const Connectivity conn = build_connectivity(grid);
  const std::vector<double> X = gather_coordinates(grid), d = test_grids::twisting_motion(X, 0.1);
  Case3 c3 = make_case_3d(grid, 0.7, 6);
  const Scheme<3> &s = c3.s;
  expect_motion_source_3d(conn, s, X, c3.q, d, motion_sources<3>(conn, s, X, c3.q, {d})[0], "twisted block, twisting");

  // uniform flow, far field all round
  const Grid open = test_grids::twisted_block(5, 4, 4);
  const Connectivity c2 = build_connectivity(open);
  const auto q0 = uniform_state<3>(c2, s.q_inf);
  const MotionSource U = motion_sources<3>(c2, s, X, q0, {d})[0];
  double scale = 0.0, dx = 0.0, dt = 0.0;
  for (std::size_t i = 0; i < U.dR_dx.size(); ++i) {
    scale = std::max(scale, std::abs(U.dR_dxdot[i]));
    dx = std::max(dx, std::abs(U.dR_dx[i]));
    dt = std::max(dt, std::abs(U.dR_dxdot[i] + U.dV_q[i]));
  }
  std::printf("  uniform flow, twisting deformation: |dR/dx x~| %.2e, |dR/dxdot x~ + dV q| %.2e (terms %.2e)\n", dx,
              dt, scale);
  EXPECT_GT(scale, 1e-3);
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(dt, 1e-12 * (1 + scale));
}

// c_L, c_D and c_M along each direction the frequency domain uses: δq, δx,
// δẋ, and δx with the moment reference point moving with the body (dref, as
// lfd_solver.cpp passes it for the rigid modes), against central differences.
TEST(LoadTangent, MatchesFiniteDifferences) {
  const MotionCase c = make_setup(3);
  const MotionMode m = parse_mode("pitch", 0.25, 0.75);
  const std::vector<double> dX = grid_perturbation(c.conn, c.X, m, DeformationOptions{});
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> dq(c.q.size());
  for (auto &x : dq) x = 0.01 * u(rng);
  const double e = 1e-6;
  // the moment reference point's displacement under the pitch mode (about 0.25, reference at 0.25 + 0.1)
  LoadAxes axes = c.axes;
  axes.moment_axis = 0.35;
  axes.reference_up = 0.02;
  double ref[3] = {axes.moment_axis, axes.reference_up, 0.0}, dref[3] = {0.0, 0.0, 0.0};
  mode_displacement(m, 2, ref, dref);
  ASSERT_NE(dref[1], 0.0); // the pitch mode moves a point off its axis
  auto loads = [&](const std::vector<double> &q, const std::vector<double> &X, const std::vector<double> *Xdot,
                   double shift = 0.0) {
    const auto g = compute_geometry(c.conn, X.data(), Xdot ? Xdot->data() : nullptr);
    LoadAxes a = axes;
    a.moment_axis += shift * dref[0];
    a.reference_up += shift * dref[1];
    return integrate_loads<2, double>(c.conn, c.s, g, X.data(), q.data(), a);
  };
  const auto expect_tangent = [&](const LoadTangent<2> &t, const Loads<double> &Lp, const Loads<double> &Lm,
                                  const char *what) {
    const double fd[3] = {(Lp.CL - Lm.CL) / (2 * e), (Lp.CD - Lm.CD) / (2 * e), (Lp.CM - Lm.CM) / (2 * e)};
    EXPECT_NEAR(t.CL, fd[0], 1e-7 * (1 + std::abs(fd[0]))) << what;
    EXPECT_NEAR(t.CD, fd[1], 1e-7 * (1 + std::abs(fd[1]))) << what;
    EXPECT_NEAR(t.CM, fd[2], 1e-7 * (1 + std::abs(fd[2]))) << what;
    // a tangent of exactly zero would pass the bounds above trivially
    EXPECT_GT(std::abs(t.CM), 1e-4) << what;
  };
  const std::vector<std::vector<double>> none;
  const std::vector<double> zero(c.X.size(), 0.0), vp = axpy(zero, e, dX), vm = axpy(zero, -e, dX);
  expect_tangent(load_tangent<2>(c.conn, c.s, axes, c.X, c.q, &dq, nullptr, nullptr, none),
                 loads(axpy(c.q, e, dq), c.X, nullptr), loads(axpy(c.q, -e, dq), c.X, nullptr), "along q");
  expect_tangent(load_tangent<2>(c.conn, c.s, axes, c.X, c.q, nullptr, &dX, nullptr, none),
                 loads(c.q, axpy(c.X, e, dX), nullptr), loads(c.q, axpy(c.X, -e, dX), nullptr), "along x");
  expect_tangent(load_tangent<2>(c.conn, c.s, axes, c.X, c.q, nullptr, nullptr, &dX, none),
                 loads(c.q, c.X, &vp), loads(c.q, c.X, &vm), "along xdot");
  const auto body = load_tangent<2>(c.conn, c.s, axes, c.X, c.q, nullptr, &dX, nullptr, none, dref);
  expect_tangent(body, loads(c.q, axpy(c.X, e, dX), nullptr, e), loads(c.q, axpy(c.X, -e, dX), nullptr, -e),
                 "along x, body-fixed moment reference");
  // the moving reference changes c_M by the force times the reference's displacement
  const auto fixed = load_tangent<2>(c.conn, c.s, axes, c.X, c.q, nullptr, &dX, nullptr, none);
  EXPECT_GT(std::abs(body.CM - fixed.CM), 1e-6);
}

TEST(Deformation, WallFollowsTheModeAndFarFieldStays) {
  const MotionCase c = make_setup(4);
  const MotionMode m = parse_mode("pitch", 0.25, 0.75);
  DeformationOptions o;
  o.decay_radius = 1.5;
  const std::vector<double> dX = grid_perturbation(c.conn, c.X, m, o);
  for (int n : wall_nodes(c.conn)) {
    double d[3];
    mode_displacement(m, 2, &c.X[3 * n], d);
    EXPECT_DOUBLE_EQ(dX[3 * n], d[0]);
    EXPECT_DOUBLE_EQ(dX[3 * n + 1], d[1]);
  }
  // nodes farther than the decay radius from the wall do not move
  const auto wn = wall_nodes(c.conn);
  for (std::size_t n = 0; n < c.conn.nodes; ++n) {
    double dmin = 1e300;
    for (int w : wn) dmin = std::min(dmin, std::hypot(c.X[3 * n] - c.X[3 * w], c.X[3 * n + 1] - c.X[3 * w + 1]));
    if (dmin > 1.5) {
      EXPECT_EQ(dX[3 * n] * dX[3 * n] + dX[3 * n + 1] * dX[3 * n + 1], 0.0);
    }
  }
}

// one blend for several modes (shared weights) gives each mode what it gets alone
TEST(Deformation, ModesTogetherEqualModesAlone) {
  const MotionCase c = make_setup(5);
  const std::vector<MotionMode> modes = {parse_mode("pitch", 0.25, 0.75), parse_mode("plunge", 0.25, 0.75),
                                         parse_mode("flap", 0.25, 0.75)};
  const auto together = grid_perturbations(c.conn, c.X, modes, DeformationOptions{});
  ASSERT_EQ(together.size(), modes.size());
  for (std::size_t j = 0; j < modes.size(); ++j)
    EXPECT_EQ(together[j], grid_perturbation(c.conn, c.X, modes[j], DeformationOptions{})) << modes[j].name;
}
