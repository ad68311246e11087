// A genuinely three-dimensional test grid: a smoothly curved multi-layer box
// whose interior nodes are moved at random, so that no face is planar (the
// case where the mean-velocity grid flux of a planar face is not exact, and
// where an extruded one-layer grid shows nothing), and a smooth motion field
// that twists the faces. And a grid in other units: any grid scaled and
// shifted, the one-layer parabolic-arc wing of the 3D reference tests.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "mesh/grid.hpp"
#include "mesh/grid_factory.hpp"

namespace sdeu::test_grids {

// ni × nj × nk cells on [−L, L] × [0, W] × [−L, L] (x, span y, up z), curved
// by sines and with interior nodes jittered by ±`jitter` of a cell; all
// boundary faces far field (j-min given a patch, or it would be a wall).
inline Grid twisted_block(int ni, int nj, int nk, unsigned seed = 7, double jitter = 0.2, double L = 2.0,
                          double W = 1.5) {
  Grid g;
  g.dim = 3;
  Block b;
  b.resize(ni, nj, nk);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double hx = 2 * L / ni, hy = W / nj, hz = 2 * L / nk;
  for (int k = 0; k <= nk; ++k)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) {
        const double xi = -L + hx * i, eta = hy * j, zeta = -L + hz * k;
        const bool interior = i > 0 && i < ni && j > 0 && j < nj && k > 0 && k < nk;
        const double r = interior ? jitter : 0.0;
        const std::size_t n = b.node(i, j, k);
        b.x[n] = xi + 0.15 * std::sin(M_PI * zeta / L) + 0.1 * eta * zeta + r * hx * u(rng);
        b.y[n] = eta + 0.1 * std::sin(M_PI * xi / L) + r * hy * u(rng);
        b.z[n] = zeta + 0.15 * std::sin(M_PI * xi / L) * (1.0 + 0.3 * eta) + r * hz * u(rng);
      }
  g.blocks.push_back(b);
  g.patches.push_back({0, BlockSide::JMin, {0, 0}, {ni, nk}, BoundaryKind::FarField});
  return g;
}

// A smooth node motion that varies over every face (twists it): per node at
// (x, y, z), δx = (0.4 sin(1.3y + 0.5z), 0.3 sin 0.9x, 0.5 cos(0.7x + 0.4y)(0.2 + z)) · scale.
inline std::vector<double> twisting_motion(const std::vector<double> &X, double scale = 1.0) {
  std::vector<double> d(X.size());
  for (std::size_t n = 0; n < X.size() / 3; ++n) {
    const double x = X[3 * n], y = X[3 * n + 1], z = X[3 * n + 2];
    d[3 * n] = scale * 0.4 * std::sin(1.3 * y + 0.5 * z);
    d[3 * n + 1] = scale * 0.3 * std::sin(0.9 * x);
    d[3 * n + 2] = scale * 0.5 * std::cos(0.7 * x + 0.4 * y) * (0.2 + z);
  }
  return d;
}

// x ↦ scale·x + shift for every node
inline void scale_and_shift(Grid &g, double scale, const double shift[3]) {
  for (auto &b : g.blocks)
    for (std::size_t n = 0; n < b.node_count(); ++n) {
      b.x[n] = scale * b.x[n] + shift[0];
      b.y[n] = scale * b.y[n] + shift[1];
      b.z[n] = scale * b.z[n] + shift[2];
    }
}

// the 3 % parabolic arc (H-grid, 40 × 12 cells per block), one layer of
// depth 0.6 chords, scaled and shifted
inline Grid arc_wing(double scale, const double shift[3]) {
  GridSpec g;
  g.airfoil = "parabolic:0.03";
  g.ni = 40;
  g.ni_airfoil = 20;
  g.nj = 12;
  g.extrude = 0.6;
  Grid grid = make_grid(g);
  scale_and_shift(grid, scale, shift);
  return grid;
}

} // namespace sdeu::test_grids
