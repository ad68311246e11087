// The spatial discretization against what must hold exactly or to a known
// order: free-stream preservation on curved, moving and deforming grids
// (GCL), discrete conservation, Roe consistency and upwinding, MUSCL
// exactness for linear data, the 3D path reproducing 2D, and the residual's
// order of accuracy on a stationary isentropic vortex.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "grids_for_tests.hpp"
#include "mesh/connectivity.hpp"
#include "mesh/geometry.hpp"
#include "physics/residual.hpp"

using namespace sdeu;

namespace {

// In-plane flow angle: α in 2D; in 3D the test grids lie in the x–y plane,
// which is the chord–span plane, so the same angle is a sideslip.
template <int D> Scheme<D> scheme_at(double mach, double angle, const Connectivity &conn, const std::vector<double> &X) {
  Scheme<D> s;
  s.q_inf = D == 2 ? free_stream_state<D>(mach, angle, 0.0, s.gas) : free_stream_state<D>(mach, 0.0, angle, s.gas);
  set_limiter_scale<D>(s, conn, X, 1.0);
  return s;
}

template <int D> double max_abs_residual(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                         const std::vector<double> &q, const std::vector<double> *subtract = nullptr) {
  std::vector<double> R(q.size());
  residual<D>(conn, s, g, q.data(), R.data());
  double m = 0.0;
  for (std::size_t i = 0; i < R.size(); ++i) m = std::max(m, std::abs(R[i] - (subtract ? (*subtract)[i] : 0.0)));
  return m;
}

State<double, 2> random_state(std::mt19937 &rng) {
  std::uniform_real_distribution<double> u(-0.8, 0.8), r(0.5, 1.5);
  Primitive<double, 2> w;
  w.rho = r(rng);
  w.u[0] = u(rng);
  w.u[1] = u(rng);
  w.p = r(rng) / 1.4;
  return to_conserved<2>(w, Gas{});
}

} // namespace

TEST(Roe, ConsistentWithPhysicalFlux) {
  std::mt19937 rng(1);
  Gas gas;
  RoeOptions opt;
  for (int t = 0; t < 100; ++t) {
    const State<double, 2> q = random_state(rng);
    const double th = 0.7 * t;
    const Vector<double, 2> n{{std::cos(th), std::sin(th)}};
    const double vn = 0.01 * t - 0.5;
    const State<double, 2> F = roe_flux<2>(q, q, n, vn, gas, opt);
    const State<double, 2> P = physical_flux<2>(q, to_primitive<2>(q, gas), n, vn);
    for (int m = 0; m < 4; ++m) EXPECT_NEAR(F[m], P[m], 1e-14 * (1 + std::abs(P[m])));
  }
}

TEST(Roe, FullUpwindingInSupersonicFlow) {
  Gas gas;
  RoeOptions opt;
  const Vector<double, 2> n{{1.0, 0.0}};
  for (double sign : {1.0, -1.0}) {
    Primitive<double, 2> wL{1.0, {{sign * 2.2, 0.1}}, 1.0 / 1.4}, wR{1.1, {{sign * 2.4, -0.05}}, 1.05 / 1.4};
    const State<double, 2> qL = to_conserved<2>(wL, gas), qR = to_conserved<2>(wR, gas);
    const State<double, 2> F = roe_flux<2>(qL, qR, n, 0.0, gas, opt);
    const State<double, 2> &up = sign > 0 ? qL : qR;
    const State<double, 2> P = physical_flux<2>(up, to_primitive<2>(up, gas), n, 0.0);
    for (int m = 0; m < 4; ++m) EXPECT_NEAR(F[m], P[m], 1e-13);
  }
}

TEST(Muscl, ExactForLinearData) {
  MusclOptions opt;
  for (double e : {1e-300, 1e-12, 1e-3}) {
    State<double, 2> eps;
    for (int m = 0; m < 4; ++m) eps[m] = e;
    State<double, 2> qm, q0, qp;
    for (int m = 0; m < 4; ++m) {
      const double slope = 0.3 * m - 0.4, base = 1.0 + m;
      qm[m] = base - slope;
      q0[m] = base;
      qp[m] = base + slope;
    }
    const State<double, 2> f = muscl_face_state<2>(qm, q0, qp, opt, eps);
    for (int m = 0; m < 4; ++m) EXPECT_NEAR(f[m], q0[m] + 0.5 * (qp[m] - q0[m]), 1e-15);
  }
}

TEST(Muscl, VanAlbadaIsEquation19) {
  // Ψ(r)·b with Ψ = (r² + r)/(r² + 1), r = a/b, for ε → 0.
  for (double a : {-1.3, 0.2, 0.7, 2.5})
    for (double b : {-0.4, 0.3, 1.1}) {
      const double r = a / b;
      EXPECT_NEAR(van_albada_slope(a, b, 1e-300), (r * r + r) / (r * r + 1) * b, 1e-14);
    }
}

TEST(FreeStream, PreservedOnCurvedGrid) {
  for (int D : {2, 3}) {
    const Grid g2 = test_grids::curved_box(24);
    if (D == 2) {
      const Connectivity conn = build_connectivity(g2);
      const auto X = gather_coordinates(g2);
      const auto s = scheme_at<2>(0.8, 0.3, conn, X);
      const auto geo = compute_geometry(conn, X.data());
      EXPECT_LT(max_abs_residual<2>(conn, s, geo, uniform_state<2>(conn, s.q_inf)), 1e-14);
    } else {
      // extruded: the k faces are slip walls, free stream in the plane passes them
      const Grid g3 = test_grids::extrude(g2, 0.3);
      const Connectivity conn = build_connectivity(g3);
      const auto X = gather_coordinates(g3);
      const auto s = scheme_at<3>(0.8, 0.3, conn, X);
      const auto geo = compute_geometry(conn, X.data());
      EXPECT_LT(max_abs_residual<3>(conn, s, geo, uniform_state<3>(conn, s.q_inf)), 1e-14);
    }
  }
}

// On a moving grid R(q∞; x, ẋ) must equal q∞ dV/dt, the dV/dt of the cells'
// own volume formula (taken by forward AD of cell_volume): the GCL.
TEST(FreeStream, PreservedOnMovingAndDeformingGrids) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  const Grid g = test_grids::curved_box(20);
  const Connectivity conn = build_connectivity(g);
  const auto X = gather_coordinates(g);
  const auto s = scheme_at<2>(0.6, 0.1, conn, X);
  const auto q = uniform_state<2>(conn, s.q_inf);
  for (int motion = 0; motion < 3; ++motion) {
    std::vector<double> Xdot(X.size(), 0.0);
    for (std::size_t n = 0; n < conn.nodes; ++n) {
      const double x = X[3 * n], y = X[3 * n + 1];
      if (motion == 0) { Xdot[3 * n] = 0.3; Xdot[3 * n + 1] = -0.2; }          // translation
      if (motion == 1) { Xdot[3 * n] = -0.4 * y; Xdot[3 * n + 1] = 0.4 * x; }  // rotation
      if (motion == 2) {                                                        // deformation
        Xdot[3 * n] = 0.2 * std::sin(x) * std::cos(0.5 * y);
        Xdot[3 * n + 1] = 0.3 * std::cos(0.3 * x * y);
      }
    }
    const auto geo = compute_geometry(conn, X.data(), Xdot.data());
    std::vector<AD> Xad(X.size());
    for (std::size_t i = 0; i < X.size(); ++i) Xad[i] = AD(X[i], Eigen::Matrix<double, 1, 1>(Xdot[i]));
    std::vector<double> qdV(q.size());
    for (std::size_t c = 0; c < conn.cells; ++c) {
      const double dVdt = cell_volume(conn, c, Xad.data()).derivatives()[0];
      for (int m = 0; m < 4; ++m) qdV[4 * c + m] = -s.q_inf[m] * dVdt;
    }
    // R = −q∞ dV/dt ⇔ d(Vq)/dt + R = 0 for q ≡ q∞
    EXPECT_LT(max_abs_residual<2>(conn, s, geo, q, &qdV), 1e-14) << "motion " << motion;
  }
}

TEST(Conservation, InteriorFluxesCancelAcrossBlocks) {
  const Grid g = test_grids::curved_box_two_blocks(16);
  const Connectivity conn = build_connectivity(g);
  const Connectivity one = build_connectivity(test_grids::curved_box(16));
  EXPECT_EQ(conn.faces.size(), one.faces.size());
  EXPECT_EQ(conn.interior_faces, one.interior_faces);
  const auto X = gather_coordinates(g);
  const auto s = scheme_at<2>(0.7, 0.2, conn, X);
  const auto geo = compute_geometry(conn, X.data());
  std::mt19937 rng(3);
  std::vector<double> q(conn.cells * 4);
  for (std::size_t c = 0; c < conn.cells; ++c) {
    const auto qc = random_state(rng);
    for (int m = 0; m < 4; ++m) q[4 * c + m] = qc[m];
  }
  std::vector<double> R(q.size());
  residual<2>(conn, s, geo, q.data(), R.data());
  double total[4] = {0, 0, 0, 0}, boundary[4] = {0, 0, 0, 0};
  for (std::size_t c = 0; c < conn.cells; ++c)
    for (int m = 0; m < 4; ++m) total[m] += R[4 * c + m];
  for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f) {
    const auto F = face_flux<2>(s, conn.faces[f], geo, f, q.data(), circulation<2>(conn, s, geo, q.data()));
    for (int m = 0; m < 4; ++m) boundary[m] += F[m];
  }
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(total[m], boundary[m], 1e-12);
}

// The 3D code on a one-layer extrusion reproduces the 2D residual.
TEST(ThreeD, ExtrudedGridReproducesTwoD) {
  const Grid g2 = test_grids::curved_box(12);
  const Grid g3 = test_grids::extrude(g2, 1.0);
  const Connectivity c2 = build_connectivity(g2), c3 = build_connectivity(g3);
  ASSERT_EQ(c2.cells, c3.cells);
  const auto X2 = gather_coordinates(g2), X3 = gather_coordinates(g3);
  const auto s2 = scheme_at<2>(0.7, 0.05, c2, X2);
  auto s3 = scheme_at<3>(0.7, 0.05, c3, X3);
  // the same limiter scale (h = √A in 2D, ∛V in 3D differ on a one-layer grid)
  std::map<std::pair<int, int>, std::size_t> face2;
  for (std::size_t f = 0; f < c2.faces.size(); ++f) face2[{c2.faces[f].cell[1], c2.faces[f].cell[2]}] = f;
  for (std::size_t f = 0; f < c3.faces.size(); ++f) {
    auto it = face2.find({c3.faces[f].cell[1], c3.faces[f].cell[2]});
    const State<double, 2> &e2 = it != face2.end() ? s2.limiter_eps[it->second] : s2.limiter_eps[0];
    s3.limiter_eps[f] = State<double, 3>{{e2[0], e2[1], e2[2], e2[1], e2[3]}};
  }
  std::mt19937 rng(5);
  std::vector<double> q2(c2.cells * 4), q3(c3.cells * 5);
  for (std::size_t c = 0; c < c2.cells; ++c) {
    const auto qc = random_state(rng);
    for (int m = 0; m < 3; ++m) q2[4 * c + m] = q3[5 * c + m] = qc[m];
    q2[4 * c + 3] = q3[5 * c + 4] = qc[3];
    q3[5 * c + 3] = 0.0;
  }
  std::vector<double> R2(q2.size()), R3(q3.size());
  residual<2>(c2, s2, compute_geometry(c2, X2.data()), q2.data(), R2.data());
  residual<3>(c3, s3, compute_geometry(c3, X3.data()), q3.data(), R3.data());
  for (std::size_t c = 0; c < c2.cells; ++c) {
    for (int m = 0; m < 3; ++m) EXPECT_NEAR(R2[4 * c + m], R3[5 * c + m], 1e-12);
    EXPECT_NEAR(R3[5 * c + 3], 0.0, 1e-12);  // no z-momentum source (the k walls carry only pressure, ±)
    EXPECT_NEAR(R2[4 * c + 3], R3[5 * c + 4], 1e-12);
  }
}

// Stationary isentropic vortex (an exact steady Euler solution): the
// residual per unit volume at the exact point values is the truncation error,
// which falls as h² on smooth curved grids.
TEST(OrderOfAccuracy, IsentropicVortexTruncationError) {
  const double gamma = 1.4, beta = 5.0;
  auto exact = [&](double x, double y) {
    const double r2 = x * x + y * y, e = std::exp(0.5 * (1 - r2));
    const double T = 1 - (gamma - 1) * beta * beta / (8 * gamma * M_PI * M_PI) * e * e;
    Primitive<double, 2> w;
    w.rho = std::pow(T, 1 / (gamma - 1));
    const double p = w.rho * T;                 // units ρ∞ = p∞ = 1 ...
    w.u[0] = -beta / (2 * M_PI) * y * e / std::sqrt(gamma); // ... rescaled to a∞ = 1
    w.u[1] = beta / (2 * M_PI) * x * e / std::sqrt(gamma);
    w.p = p / gamma;
    return to_conserved<2>(w, Gas{});
  };
  std::vector<double> err;
  for (int n : {32, 64, 128}) {
    const Grid g = test_grids::curved_box(n, 5.0, 0.4);
    const Connectivity conn = build_connectivity(g);
    const auto X = gather_coordinates(g);
    auto s = scheme_at<2>(1e-3, 0.0, conn, X);
    s.q_inf = exact(1e3, 1e3);
    const auto geo = compute_geometry(conn, X.data());
    std::vector<double> q(conn.cells * 4), R(q.size());
    for (std::size_t c = 0; c < conn.cells; ++c) {
      const auto p = cell_centroid(conn, c, X.data());
      const auto qc = exact(p[0], p[1]);
      for (int m = 0; m < 4; ++m) q[4 * c + m] = qc[m];
    }
    residual<2>(conn, s, geo, q.data(), R.data());
    double sum = 0.0, vol = 0.0;
    for (std::size_t c = 0; c < conn.cells; ++c) {
      const auto &ci = conn.cell_index[c];
      if (ci.i < 2 || ci.j < 2 || ci.i >= n - 2 || ci.j >= n - 2) continue;
      for (int m = 0; m < 4; ++m) sum += std::pow(R[4 * c + m] / geo.volume[c], 2) * geo.volume[c];
      vol += geo.volume[c];
    }
    err.push_back(std::sqrt(sum / vol));
  }
  const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
  std::printf("truncation error L2: %.3e %.3e %.3e, observed order %.2f %.2f\n", err[0], err[1], err[2], p1, p2);
  EXPECT_GE(p2, 1.8);
  EXPECT_GE(p1, 1.6);
}
