// Small analytic grids for unit tests: a smoothly curved box (one block), its
// split into two blocks, a one-layer extrusion of a 2D grid into 3D, and a
// genuinely 3D wing grid (a warped multi-layer extrusion of a small C-grid).
#pragma once

#include <cmath>

#include "mesh/grid.hpp"
#include "mesh/grid_factory.hpp"

namespace sdeu::test_grids {

// [−L, L]² mapped by x = ξ + a sin(πη/L), y = η + a sin(πξ/L): smooth, curved,
// non-orthogonal; every boundary face is far field.
inline Grid curved_box(int n, double L = 5.0, double amp = 0.4) {
  Grid g;
  g.dim = 2;
  Block b;
  b.resize(n, n, 0);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double xi = -L + 2 * L * i / n, eta = -L + 2 * L * j / n;
      b.x[b.node(i, j)] = xi + amp * std::sin(M_PI * eta / L);
      b.y[b.node(i, j)] = eta + amp * std::sin(M_PI * xi / L);
    }
  g.blocks.push_back(b);
  g.patches.push_back({0, BlockSide::JMin, {0, 0}, {n, 1}, BoundaryKind::FarField});
  return g;
}

// The same box cut at i = n/2 into two blocks that abut.
inline Grid curved_box_two_blocks(int n, double L = 5.0, double amp = 0.4) {
  const Grid one = curved_box(n, L, amp);
  const Block &b = one.blocks[0];
  Grid g;
  g.dim = 2;
  for (int part = 0; part < 2; ++part) {
    const int i0 = part == 0 ? 0 : n / 2, ni = part == 0 ? n / 2 : n - n / 2;
    Block p;
    p.resize(ni, n, 0);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= ni; ++i) {
        p.x[p.node(i, j)] = b.x[b.node(i0 + i, j)];
        p.y[p.node(i, j)] = b.y[b.node(i0 + i, j)];
      }
    g.blocks.push_back(p);
    g.patches.push_back({part, BlockSide::JMin, {0, 0}, {ni, 1}, BoundaryKind::FarField});
  }
  return g;
}

// One cell layer of thickness `depth` in z; k-faces are slip walls, so the 3D
// scheme on this grid reproduces the 2D one.
inline Grid extrude(const Grid &g2, double depth = 1.0) {
  Grid g;
  g.dim = 3;
  for (std::size_t bi = 0; bi < g2.blocks.size(); ++bi) {
    const Block &b2 = g2.blocks[bi];
    Block b;
    b.resize(b2.ni, b2.nj, 1);
    for (int k = 0; k <= 1; ++k)
      for (int j = 0; j <= b2.nj; ++j)
        for (int i = 0; i <= b2.ni; ++i) {
          b.x[b.node(i, j, k)] = b2.x[b2.node(i, j)];
          b.y[b.node(i, j, k)] = b2.y[b2.node(i, j)];
          b.z[b.node(i, j, k)] = k * depth;
        }
    g.blocks.push_back(b);
    g.patches.push_back({int(bi), BlockSide::KMin, {0, 0}, {b2.ni, b2.nj}, BoundaryKind::Symmetry});
    g.patches.push_back({int(bi), BlockSide::KMax, {0, 0}, {b2.ni, b2.nj}, BoundaryKind::Symmetry});
  }
  for (const auto &p : g2.patches) {
    BoundaryPatch q = p;
    q.lo = {p.lo[0], 0};
    q.hi = {p.hi[0], 1};
    g.patches.push_back(q);
  }
  return g;
}

// A small C-grid around a NACA 0012 (wall, wake cut, far field) extruded
// into `layers` layers over the span `depth` (symmetry planes at both ends,
// extrude_grid), then warped so that no face is planar and no two layers
// alike: each spanwise node plane twisted about the quarter chord and
// sheared, every node moved spanwise by a fraction of a layer. The
// displacement is a function of the node's own position, so the two
// bit-identical nodes of the wake cut stay bit-identical (the connectivity
// finds the cut by coordinate matching).
inline Grid warped_c_wing(int ni = 28, int nj = 6, int layers = 3, double depth = 0.6) {
  GridSpec gs;
  gs.ni = ni;
  gs.nj = nj;
  gs.ni_wake = 4;
  gs.farfield = 4.0;
  gs.wall_spacing = 0.02;
  gs.le_spacing = 0.04;
  gs.te_spacing = 0.04;
  gs.smoothing_iterations = 0;
  Grid g = extrude_grid(make_grid(gs), depth, layers);
  const double dk = depth / layers;
  for (Block &b : g.blocks)
    for (std::size_t n = 0; n < b.node_count(); ++n) {
      const double x = b.x[n], y = b.y[n], z = b.z[n], s = -y / depth; // s: 0 … 1 along the span
      const double twist = 0.08 * s - 0.03 * s * s, c = std::cos(twist), sn = std::sin(twist);
      b.x[n] = 0.25 + c * (x - 0.25) + sn * z + 0.1 * s;
      b.z[n] = -sn * (x - 0.25) + c * z + 0.05 * s * s;
      b.y[n] = y + 0.2 * dk * std::sin(3.1 * x + 2.3 * z + 7.0 * s) * std::exp(-0.05 * (x * x + z * z));
    }
  return g;
}

} // namespace sdeu::test_grids
