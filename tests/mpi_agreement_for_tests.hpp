// What the MPI agreement tests share (mpi_real_agreement.cpp: residual,
// Jacobian, time step; mpi_complex_agreement.cpp: the frequency-domain
// operator and motion sources): a smooth non-uniform state and their grids.
#pragma once

#include <cmath>
#include <vector>

#include "lann_for_tests.hpp"
#include "mesh/chgrid.hpp"
#include "mesh/partition.hpp"
#include "mesh/grid_factory.hpp"
#include "solvers/steady_solver.hpp"

namespace sdeu::test_grids {

// where entry i of a rank's owned unknowns (cell i / nv) is in a global array
// in natural order (the partition may permute the cells, mesh/partition.hpp)
inline std::size_t natural_entry(const LocalNumbering &n, std::size_t i, int nv) {
  return std::size_t(n.cell_global[i / std::size_t(nv)]) * std::size_t(nv) + i % std::size_t(nv);
}

// the agreement tests' flow: Mach 0.75, alpha 2 deg, on `grid`
template <int D> FlowProblem<D> agreement_problem(const Grid &grid, bool vortex = false) {
  FlowSpec f;
  f.mach = 0.75;
  f.alpha_deg = 2.0;
  f.farfield_vortex = vortex;
  return make_flow_problem<D>(grid, f);
}

// a smooth, physical, non-uniform state: the free stream times 1 + 5 % waves over the cell ids
template <int D> std::vector<double> wavy_state(const FlowProblem<D> &p) {
  std::vector<double> q = uniform_state<D>(p.conn, p.scheme.q_inf);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] *= 1.0 + 0.05 * std::sin(0.37 * double(i) + 0.11);
  return q;
}

// a 2D C-grid of 48 × nj cells
inline GridSpec agreement_cgrid_spec(int nj) {
  GridSpec gs;
  gs.ni_airfoil = 40;
  gs.ni_wake = 8;
  gs.nj = nj;
  return gs;
}

// a coarse LANN C-H grid of 3200 cells
inline Grid agreement_lann_grid() {
  CHGridOptions o = lann_options(40, 8, 8, 10, 6, 0.01, 0.02, 0.02);
  o.root_spacing = 0.1;
  o.tip_spacing = 0.05;
  return make_ch_grid(lann_wing(), o);
}

} // namespace sdeu::test_grids
