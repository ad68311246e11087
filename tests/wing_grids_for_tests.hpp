// Wings made from a 2D grid for unit tests: the 2D grid swept along the span
// through given node planes, with a linear planform (sweep, taper, dihedral)
// and a constant twist, symmetry planes at both ends; and a 2D state carried
// onto such a wing (constant along the span).
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "mesh/connectivity.hpp"
#include "mesh/grid_factory.hpp"

namespace sdeu::test_grids {

// x = x_le(y) + c(y) R_θ (x2, z2), z likewise, R_θ the nose-up rotation about
// the leading edge (x2 = z2 = 0). Linear in y: a cut between node planes is
// exactly the scaled, rotated airfoil; without twist every face is planar.
struct Planform {
  double sweep = 0.0, taper = 0.0, dihedral = 0.0, twist_deg = 0.0;
  double chord(double y) const { return 1.0 - taper * y; }
  double x_le(double y) const { return sweep * y; }
  double z_le(double y) const { return dihedral * y; }
};

// Node planes y[k], k along −y (decreasing y) so that (i, j, k) stays
// right-handed, as extrude_grid does; the 2D y becomes z.
inline Grid wing_from_airfoil(const Grid &g2, const std::vector<double> &y, const Planform &pf = {}) {
  const double th = pf.twist_deg * M_PI / 180.0, ct = std::cos(th), st = std::sin(th);
  // extrude_grid's topology and patches (symmetry planes at both ends), then the planform's nodes
  const int nk = int(y.size()) - 1;
  Grid g = extrude_grid(g2, 1.0, nk);
  for (std::size_t bi = 0; bi < g2.blocks.size(); ++bi) {
    const Block &b2 = g2.blocks[bi];
    Block &b = g.blocks[bi];
    for (int k = 0; k <= nk; ++k)
      for (int j = 0; j <= b2.nj; ++j)
        for (int i = 0; i <= b2.ni; ++i) {
          const double x2 = b2.x[b2.node(i, j)], z2 = b2.y[b2.node(i, j)], c = pf.chord(y[k]);
          b.x[b.node(i, j, k)] = pf.x_le(y[k]) + c * (ct * x2 + st * z2);
          b.y[b.node(i, j, k)] = y[k];
          b.z[b.node(i, j, k)] = pf.z_le(y[k]) + c * (-st * x2 + ct * z2);
        }
  }
  return g;
}

// unevenly spaced node planes from the tip (y = 1) to the root (y = 0)
inline const std::vector<double> &uneven_span() {
  static const std::vector<double> y = {1.0, 0.8, 0.55, 0.3, 0.0};
  return y;
}

// A 2D cell vector (ρ, ρu, ρv, ρE per cell) on the wing: cell (b, i, j, k)
// takes 2D cell (b, i, j), the 2D y momentum becomes the z momentum.
inline std::vector<double> state_on_wing(const Connectivity &c2, const Connectivity &c3, const std::vector<double> &q2) {
  std::map<std::array<int, 3>, std::size_t> id;
  for (std::size_t c = 0; c < c2.cells; ++c) id[{c2.cell_index[c].block, c2.cell_index[c].i, c2.cell_index[c].j}] = c;
  std::vector<double> q3;
  for (std::size_t c = 0; c < c3.cells; ++c) {
    const CellIndex &ci = c3.cell_index[c];
    const double *a = &q2[4 * id.at({ci.block, ci.i, ci.j})];
    for (double v : {a[0], a[1], 0.0, a[2], a[3]}) q3.push_back(v);
  }
  return q3;
}

} // namespace sdeu::test_grids
