// The exact geometric conservation of the 3D metrics (mesh/geometry.hpp,
// mesh/moving_grid.cpp) on a grid whose faces are not planar:
//  * the face grid fluxes of a cell sum to dV/dt, the derivative of the
//    (exact, bilinear-face) cell volume along the node velocities, by forward
//    AD and by complex step of cell_volume;
//  * the swept volumes of a step sum to V^{n+1} − V^n;
// each to round-off, where the mean-node-velocity flux v̄·S of a planar face
// misses by far more (so the checks can fail).
#include <gtest/gtest.h>

#include <complex>
#include <random>
#include "physics/scalar.hpp"

#include "grids3d_for_tests.hpp"
#include "mesh/geometry.hpp"
#include "mesh/moving_grid.hpp"

using namespace sdeu;

namespace {

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

struct Case {
  Connectivity conn;
  std::vector<double> X, W; // coordinates and a node velocity field
};

Case make_case(bool random_velocity) {
  Case c;
  c.conn = build_connectivity(test_grids::twisted_block(5, 4, 4));
  c.X = gather_coordinates(test_grids::twisted_block(5, 4, 4));
  if (random_velocity) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    c.W.resize(c.X.size());
    for (auto &w : c.W) w = u(rng);
  } else {
    c.W = test_grids::twisting_motion(c.X);
  }
  return c;
}

// Σ_f ±g_f per cell
std::vector<double> flux_sum(const Connectivity &conn, const std::vector<double> &g) {
  std::vector<double> s(conn.cells, 0.0);
  for (std::size_t f = 0; f < conn.faces.size(); ++f) {
    s[conn.faces[f].cell[1]] += g[f];
    if (conn.faces[f].cell[2] != kNoCell) s[conn.faces[f].cell[2]] -= g[f];
  }
  return s;
}

double mean_volume(const Case &c) {
  const auto V = compute_geometry(c.conn, c.X.data()).volume;
  double s = 0.0;
  for (double v : V) s += v;
  return s / double(V.size());
}

} // namespace

TEST(ExactGcl3D, FaceGridFluxesSumToTheVolumeRate) {
  for (bool random_velocity : {true, false}) {
    const Case c = make_case(random_velocity);
    const Geometry<double> g = compute_geometry(c.conn, c.X.data(), c.W.data());
    const std::vector<double> sum = flux_sum(c.conn, g.grid_flux);
    // dV/dt by forward AD and by complex step of the cell volume along W
    std::vector<Dual> Xd(c.X.size());
    std::vector<std::complex<double>> Xc(c.X.size());
    const double h = 1e-30;
    for (std::size_t i = 0; i < c.X.size(); ++i) {
      Xd[i] = Dual(c.X[i], Eigen::Matrix<double, 1, 1>(c.W[i]));
      Xc[i] = std::complex<double>(c.X[i], h * c.W[i]);
    }
    // the planar-face flux v̄·S for comparison
    std::vector<double> planar(c.conn.faces.size());
    for (std::size_t f = 0; f < c.conn.faces.size(); ++f) {
      double v[3] = {0, 0, 0};
      for (int a = 0; a < 4; ++a)
        for (int d = 0; d < 3; ++d) v[d] += 0.25 * c.W[3 * c.conn.faces[f].node[a] + d];
      planar[f] = v[0] * g.area[f][0] + v[1] * g.area[f][1] + v[2] * g.area[f][2];
    }
    const std::vector<double> planar_sum = flux_sum(c.conn, planar);
    double worst_ad = 0.0, worst_cs = 0.0, worst_planar = 0.0, rate = 0.0;
    for (std::size_t cell = 0; cell < c.conn.cells; ++cell) {
      const double dV = cell_volume(c.conn, cell, Xd.data()).derivatives()[0];
      const double dVc = cell_volume(c.conn, cell, Xc.data()).imag() / h;
      worst_ad = std::max(worst_ad, std::abs(sum[cell] - dV));
      worst_cs = std::max(worst_cs, std::abs(sum[cell] - dVc));
      worst_planar = std::max(worst_planar, std::abs(planar_sum[cell] - dV));
      rate = std::max(rate, std::abs(dV));
    }
    const double V = mean_volume(c);
    std::printf("  %s velocity: max |dV/dt| %.3e (mean V %.3e); |Σg − dV/dt| AD %.2e, complex step %.2e; "
                "mean-velocity flux %.2e\n",
                random_velocity ? "random" : "smooth", rate, V, worst_ad, worst_cs, worst_planar);
    EXPECT_LT(worst_ad, 1e-14 * (V + rate));
    EXPECT_LT(worst_cs, 1e-14 * (V + rate));
    EXPECT_GT(worst_planar, 1e-4 * rate); // the faces are twisted: v̄·S is not the volume rate
  }
}

TEST(ExactGcl3D, SweptVolumesSumToTheVolumeChange) {
  for (bool random_velocity : {true, false}) {
    const Case c = make_case(random_velocity);
    std::vector<double> X1(c.X);
    for (std::size_t i = 0; i < X1.size(); ++i) X1[i] += 0.05 * c.W[i];
    const std::vector<double> dV = swept_volumes(c.conn, c.X, X1);
    const std::vector<double> sum = flux_sum(c.conn, dV);
    const auto V0 = compute_geometry(c.conn, c.X.data()).volume, V1 = compute_geometry(c.conn, X1.data()).volume;
    double worst = 0.0, change = 0.0;
    for (std::size_t cell = 0; cell < c.conn.cells; ++cell) {
      worst = std::max(worst, std::abs(sum[cell] - (V1[cell] - V0[cell])) / V0[cell]);
      change = std::max(change, std::abs(V1[cell] - V0[cell]) / V0[cell]);
    }
    std::printf("  %s motion: max |ΔV|/V %.3e, max |Σ δV_f − ΔV|/V %.2e\n", random_velocity ? "random" : "smooth",
                change, worst);
    EXPECT_GT(change, 1e-3);
    EXPECT_LT(worst, 1e-14);
  }
}
