// Everything fixed about a flow problem once the grid and the conditions are
// known: connectivity, coordinates, mean-grid metrics, the scheme. Built once,
// passed by const reference to the solvers (grid → metrics → residual →
// solver → loads → output).
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "mesh/connectivity.hpp"
#include "mesh/geometry.hpp"
#include "mesh/reference_geometry.hpp"
#include "physics/flow_conditions.hpp"
#include "physics/loads.hpp"

namespace sdeu {

class Halo; // parallel/halo.hpp

template <int D> struct FlowProblem {
  static constexpr int NV = D + 2;
  Grid grid;
  Connectivity conn;
  std::vector<double> X;   // node coordinates (mean grid)
  Geometry<double> geom;   // metrics of the mean grid at rest
  Scheme<D> scheme;
  FlowSpec flow;
  ReferenceGeometry ref; // c_ref, S_ref, root leading edge: from the grid once
  LoadAxes axes;
  // On more than one MPI rank, one rank's part (parallel/distributed_problem.hpp):
  // conn, geom and the scheme's per-face data are local, the local cells
  // [0, owned()) are this rank's, the last ghost_cells are ghosts, `halo`
  // exchanges them; grid is empty. On one rank: the whole problem, no halo.
  std::size_t ghost_cells = 0;
  std::shared_ptr<const Halo> halo;

  std::size_t unknowns() const { return conn.cells * NV; }
  std::size_t owned() const { return conn.cells - ghost_cells; }
};

// The load axes of the reference geometry: coefficients on S_ref and c_ref,
// the moment about the spanwise axis through the station moment_axis.
inline LoadAxes load_axes(const FlowSpec &flow, const ReferenceGeometry &ref) {
  LoadAxes a;
  a.alpha = degrees_to_radians(flow.alpha_deg);
  a.moment_axis = ref.station(flow.moment_axis);
  a.reference_up = ref.z_le;
  a.q_inf = 0.5 * flow.mach * flow.mach;
  a.ref_area = ref.area;
  a.ref_chord = ref.chord;
  return a;
}

// `ref`, if given, is used instead of the grid's own (a coarse grid of grid
// sequencing keeps the fine grid's reference).
template <int D>
FlowProblem<D> make_flow_problem(Grid grid, const FlowSpec &flow, const ReferenceGeometry *ref = nullptr) {
  FlowProblem<D> p;
  p.grid = std::move(grid);
  p.conn = build_connectivity(p.grid);
  p.X = gather_coordinates(p.grid);
  p.geom = compute_geometry(p.conn, p.X.data());
  p.ref = ref ? *ref : make_reference_geometry(p.conn, p.X, flow.ref_chord, flow.ref_area);
  // the limiter's ε ∝ (K h)³ with h in c_ref (the grids' chords): the scheme
  // does not depend on the grid's length unit
  p.scheme = make_scheme<D>(flow, p.conn, p.X, p.ref.chord);
  if (flow.farfield_vortex) set_farfield_vortex<D>(p.scheme, p.conn, p.X, flow);
  p.flow = flow;
  p.axes = load_axes(flow, p.ref);
  return p;
}

// Spectral radius Σ_f (|U| + c)|S| of each cell: V/Δt = radius/CFL for the
// local pseudo time step.
template <int D> std::vector<double> spectral_radius(const FlowProblem<D> &p, const double *q) {
  std::vector<double> rad(p.conn.cells, 0.0);
  for (std::size_t fi = 0; fi < p.conn.faces.size(); ++fi) {
    const Face &f = p.conn.faces[fi];
    const auto &S = p.geom.area[fi];
    double a2 = 0.0;
    for (int d = 0; d < D; ++d) a2 += S[d] * S[d];
    const double area = std::sqrt(a2);
    for (int side : {1, 2}) {
      const int c = f.cell[side];
      if (c == kNoCell) continue;
      const auto w = to_primitive<D>(load_state<D>(q, c), p.scheme.gas);
      double un = 0.0;
      for (int d = 0; d < D; ++d) un += w.u[d] * S[d] / area;
      rad[c] += (std::abs(un - p.geom.grid_flux[fi] / area) + sound_speed<D>(w, p.scheme.gas)) * area;
    }
  }
  return rad;
}

// ‖Σ_f |F_f|‖₂²  over the owned cells: the size of the terms that cancel in
// R, so ε_mach times its root is the round-off level below which ‖R‖ cannot
// fall (flux_magnitude_norm: one rank's root).
template <int D> double flux_magnitude_squared(const FlowProblem<D> &p, const Geometry<double> &g, const double *q) {
  constexpr int NV = D + 2;
  std::vector<double> acc(p.unknowns(), 0.0);
  const double gamma = circulation<D, double>(p.conn, p.scheme, g, q);
  for (std::size_t fi = 0; fi < p.conn.faces.size(); ++fi) {
    const Face &f = p.conn.faces[fi];
    const State<double, D> F = face_flux<D, double>(p.scheme, f, g, fi, q, gamma);
    for (int side : {1, 2})
      if (f.cell[side] != kNoCell)
        for (int m = 0; m < NV; ++m) acc[NV * f.cell[side] + m] += std::abs(F[m]);
  }
  double s = 0.0;
  for (std::size_t i = 0; i < p.owned() * NV; ++i) s += acc[i] * acc[i];
  return s;
}

template <int D> double flux_magnitude_norm(const FlowProblem<D> &p, const Geometry<double> &g, const double *q) {
  return std::sqrt(flux_magnitude_squared<D>(p, g, q));
}

} // namespace sdeu
