// Grid sequencing for the steady solve: the Newton–Krylov start on the grid
// with every other node line (each block's cells merged 2 × 2, or 2 × 2 × 2),
// recursively, the converged coarse state injected into the fine cells.
//
// Why: in the damped phase of a transonic solve the Newton step is valid
// for a shock displacement of about a cell (its linearisation sees the
// shock profile, not its position), so the steps spent on moving a shock
// from where the free stream puts it to its place grow with the cells it
// crosses, i.e. with the grid size. Measured on the NACA 64A010, Mach 0.796:
// 17 damped steps on 180 × 30, a stall after 60 on 720 × 120. On the coarse
// grid the shock crosses half the cells for a quarter of the work per step;
// on the fine grid it then has to move by about a coarse cell.
#pragma once

#include <vector>

#include "mesh/grid.hpp"
#include "solvers/flow_problem.hpp"

namespace sdeu {

// Whether every block has an even number of cells along i and j (and along
// k unless it is one layer) and every patch starts and ends on a coarse
// node line, with at least `min_cells` cells left in the coarse grid.
bool coarsenable(const Grid &g, std::size_t min_cells);

// The grid of every other node line of `g` (k kept for one-layer blocks).
Grid coarsen(const Grid &g);

// The coarse problem of `fine`: its grid coarsened, the same scheme with the
// per-face data of the coarse grid (the limiter scale, the far-field
// vortex's influence coefficients).
template <int D> FlowProblem<D> coarse_problem(const FlowProblem<D> &fine) {
  FlowProblem<D> c = make_flow_problem<D>(coarsen(fine.grid), fine.flow, &fine.ref);
  auto eps_coarse = std::move(c.scheme.limiter_eps);
  auto vortex_coarse = std::move(c.scheme.vortex);
  c.scheme = fine.scheme;
  c.scheme.limiter_eps = std::move(eps_coarse);
  c.scheme.vortex = std::move(vortex_coarse);
  c.scheme.vortex.on = fine.scheme.vortex.on && !c.scheme.vortex.influence.empty();
  return c;
}

// The coarse cell holding each fine cell (grids of coarsen()).
std::vector<long> coarse_cell_of(const Grid &fine, const Connectivity &fine_conn, const Connectivity &coarse_conn);

// Injection: each fine cell takes the state of the coarse cell holding it.
template <int D>
std::vector<double> inject_state(const FlowProblem<D> &fine, const FlowProblem<D> &coarse, const std::vector<double> &qc) {
  constexpr int NV = D + 2;
  const std::vector<long> from = coarse_cell_of(fine.grid, fine.conn, coarse.conn);
  std::vector<double> q(fine.unknowns());
  for (std::size_t c = 0; c < fine.conn.cells; ++c)
    for (int m = 0; m < NV; ++m) q[NV * c + m] = qc[NV * from[c] + m];
  return q;
}

} // namespace sdeu
