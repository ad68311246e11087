// The discrete geometric conservation law of the time-domain solver
// (mesh/moving_grid.hpp): marched by BDF2 dual time stepping on a grid that
// deforms (cell volumes change), a uniform flow stays uniform to round-off,
// step after step. The same march with the instantaneous grid velocity in the
// face fluxes (ẋ^{n+1}·S^{n+1}, exact in the limit but not the discrete
// volume change) does disturb it: the check can tell a conservative grid
// flux from one that is not.
#include <gtest/gtest.h>

#include <cmath>

#include "grids3d_for_tests.hpp"
#include "grids_for_tests.hpp"
#include "mesh/geometry.hpp"
#include "mesh/motion_modes.hpp"
#include "mesh/moving_grid.hpp"
#include "physics/flow_conditions.hpp"

using namespace sdeu;

namespace {

struct March {
  double worst_defect = 0.0;       // max over steps of max |R*(q∞)| / max c_new V |q∞|
  double worst_deviation = 0.0;    // max |q − q∞| / |q∞| of the marched state
  double worst_volume_change = 0.0; // max over cells and steps of |V^{n+1} − V^n| / V^n
};

// X(t) = X̄ + A sin(ωt) dX, P steps per period, `periods` periods. Every
// step: the grid fluxes as the solver makes them (or, with `instantaneous`,
// ẋ·S at the new level), R*(q) at the state carried from the step before,
// and one update q ← q − R*/(c_new V^{n+1}) (the first correction of a dual
// time iteration, whose Jacobian diagonal holds the time term); a state that
// is not an exact solution would drift from q∞.
template <int D>
March march_uniform_flow(const Connectivity &conn, const std::vector<double> &Xbar, const std::vector<double> &dX,
                         bool instantaneous, int P = 16, int periods = 3) {
  constexpr int NV = D + 2;
  FlowSpec flow;
  flow.mach = 0.7;
  flow.alpha_deg = 2.0;
  const Scheme<D> s = make_scheme<D>(flow, conn, Xbar);
  const double A = 0.05, dt = 0.05, omega = 2.0 * M_PI / (P * dt);
  auto grid_at = [&](int n) {
    std::vector<double> X(Xbar);
    for (std::size_t i = 0; i < X.size(); ++i) X[i] += A * std::sin(omega * n * dt) * dX[i];
    return X;
  };
  std::vector<double> q = uniform_state<D>(conn, s.q_inf), q_old = q, R(q.size());
  std::vector<double> X = Xbar, V = compute_geometry(conn, X.data()).volume, V_old = V;
  std::vector<double> dV_prev(conn.faces.size(), 0.0);
  March m;
  for (int n = 0; n < P * periods; ++n) {
    const bool bdf2 = n > 0;
    const std::vector<double> X_new = grid_at(n + 1);
    std::vector<double> Xdot(dX);
    for (auto &v : Xdot) v *= A * omega * std::cos(omega * (n + 1) * dt);
    Geometry<double> g = compute_geometry(conn, X_new.data(), instantaneous ? Xdot.data() : nullptr);
    const std::vector<double> dV = swept_volumes(conn, X, X_new);
    if (!instantaneous) bdf_grid_fluxes(bdf2, dt, dV, dV_prev, &g.grid_flux);
    const BdfCoefficients c = bdf_coefficients(bdf2, dt);
    residual<D>(conn, s, g, q.data(), R.data());
    double defect = 0.0, scale = 0.0;
    for (std::size_t cell = 0; cell < conn.cells; ++cell)
      for (int k = 0; k < NV; ++k) {
        const std::size_t i = NV * cell + k;
        R[i] += c.c_new * g.volume[cell] * q[i] - c.c_n * V[cell] * q[i] + c.c_old * V_old[cell] * q_old[i];
        defect = std::max(defect, std::abs(R[i]));
        scale = std::max(scale, std::abs(c.c_new * g.volume[cell] * q[i]));
      }
    m.worst_defect = std::max(m.worst_defect, defect / scale);
    std::vector<double> q_new(q);
    for (std::size_t cell = 0; cell < conn.cells; ++cell)
      for (int k = 0; k < NV; ++k) q_new[NV * cell + k] -= R[NV * cell + k] / (c.c_new * g.volume[cell]);
    for (std::size_t cell = 0; cell < conn.cells; ++cell) {
      m.worst_volume_change = std::max(m.worst_volume_change, std::abs(g.volume[cell] - V[cell]) / V[cell]);
      for (int k = 0; k < NV; ++k)
        m.worst_deviation = std::max(m.worst_deviation, std::abs(q_new[NV * cell + k] - s.q_inf[k]) / std::abs(s.q_inf[0]));
    }
    q_old.swap(q);
    q.swap(q_new);
    V_old.swap(V);
    V = g.volume;
    X = X_new;
    dV_prev = dV;
  }
  return m;
}

// The pitch mode's blended deformation (the solver's default), decaying
// within 3 chords of a wall on the j-min side of the curved box of n cells.
std::vector<double> blended_pitch(int n) {
  Grid grid = test_grids::curved_box(n, 2.0, 0.15);
  grid.patches[0].kind = BoundaryKind::Wall;
  DeformationOptions blend;
  blend.decay_radius = 3.0;
  return grid_perturbation(build_connectivity(grid), gather_coordinates(grid), parse_mode("pitch", 0.25, 0.75), blend);
}

} // namespace

// 2D: the blended pitch shears cells and changes their areas. The boundary
// is far field for the flow (a wall would turn a uniform flow); the
// deformation is made with a wall on the j-min side.
TEST(GeometricConservation, UniformFlowStaysUniformOnADeformingGrid2D) {
  const Grid grid = test_grids::curved_box(14, 2.0, 0.15); // far field all round
  const Connectivity conn = build_connectivity(grid);
  const std::vector<double> X = gather_coordinates(grid), dX = blended_pitch(14);

  const March m = march_uniform_flow<2>(conn, X, dX, false);
  EXPECT_GT(m.worst_volume_change, 1e-3); // the deformation is not rigid: the GCL has something to hold
  EXPECT_LT(m.worst_defect, 1e-13);
  EXPECT_LT(m.worst_deviation, 1e-13);
  const March bad = march_uniform_flow<2>(conn, X, dX, true);
  EXPECT_GT(bad.worst_defect, 1e-5);
  EXPECT_GT(bad.worst_deviation, 1e-5);
}

// 3D: the extruded grid (-grid_extrude, one cell layer) under the same
// blended pitch, moving in its plane.
TEST(GeometricConservation, UniformFlowStaysUniformOnADeformingExtrudedGrid3D) {
  const std::vector<double> X2 = gather_coordinates(test_grids::curved_box(10, 2.0, 0.15)), dX2 = blended_pitch(10);
  Grid grid = test_grids::extrude(test_grids::curved_box(10, 2.0, 0.15), 0.7);
  for (auto &p : grid.patches) p.kind = BoundaryKind::FarField;
  const Connectivity conn = build_connectivity(grid);
  const std::vector<double> X = gather_coordinates(grid);
  // each layer of nodes moves as the 2D grid's (nodes numbered layer by layer)
  const std::size_t layer = X2.size() / 3;
  ASSERT_EQ(X.size(), 6 * layer);
  std::vector<double> dX(X.size(), 0.0);
  for (std::size_t n = 0; n < X.size() / 3; ++n) {
    ASSERT_EQ(X[3 * n], X2[3 * (n % layer)]);
    ASSERT_EQ(X[3 * n + 1], X2[3 * (n % layer) + 1]);
    for (int d = 0; d < 2; ++d) dX[3 * n + d] = dX2[3 * (n % layer) + d];
  }
  const March m = march_uniform_flow<3>(conn, X, dX, false);
  EXPECT_GT(m.worst_volume_change, 1e-3);
  EXPECT_LT(m.worst_defect, 1e-13);
  EXPECT_LT(m.worst_deviation, 1e-13);
  const March bad = march_uniform_flow<3>(conn, X, dX, true);
  EXPECT_GT(bad.worst_defect, 1e-5);
}

// 3D with non-planar faces: the multi-layer jittered block under the smooth
// motion that twists every face (grids3d_for_tests.hpp). The swept volumes
// of the bilinear faces are exact, so the GCL holds to round-off here too;
// the instantaneous ẋ·S does not.
TEST(GeometricConservation, UniformFlowStaysUniformOnATwistingGrid3D) {
  const Grid grid = test_grids::twisted_block(5, 4, 4);
  const Connectivity conn = build_connectivity(grid);
  const std::vector<double> X = gather_coordinates(grid), dX = test_grids::twisting_motion(X);
  const March m = march_uniform_flow<3>(conn, X, dX, false, 16, 1);
  std::printf("  twisting 3D grid: max |dV|/V per step %.3e, defect %.2e, deviation %.2e\n", m.worst_volume_change,
              m.worst_defect, m.worst_deviation);
  EXPECT_GT(m.worst_volume_change, 1e-3);
  EXPECT_LT(m.worst_defect, 1e-12);
  EXPECT_LT(m.worst_deviation, 1e-12);
  const March bad = march_uniform_flow<3>(conn, X, dX, true, 16, 1);
  EXPECT_GT(bad.worst_defect, 1e-5);
}
