// The flow conditions and scheme options of a case, and the Scheme they give
// on a grid. Angles in degrees here, radians inside the kernels.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "physics/residual.hpp"

namespace sdeu {

struct FlowSpec {
  double mach = 0.5;
  double alpha_deg = 0.0;
  double gamma = 1.4;
  double moment_axis = 0.25; // moment reference point, c_ref from the root leading edge
  double ref_chord = 0.0;    // c_ref, S_ref; ≤ 0: from the grid (mesh/reference_geometry.hpp)
  double ref_area = 0.0;
  double entropy_fix = 0.05; // δ1 of Eq. 16
  int muscl_order = 2;
  double limiter_k = 1.0;
  bool farfield_vortex = false;
};

inline double degrees_to_radians(double deg) { return deg * M_PI / 180.0; }

// X: node coordinates of the reference grid (3 per node); length_unit: c_ref
// in grid units (the limiter scale, set_limiter_scale).
template <int D>
Scheme<D> make_scheme(const FlowSpec &f, const Connectivity &conn, const std::vector<double> &X, double length_unit = 1.0) {
  Scheme<D> s;
  s.gas.gamma = f.gamma;
  s.roe.entropy_fix = f.entropy_fix;
  s.muscl.order = f.muscl_order == 1 ? Reconstruction::FirstOrder : Reconstruction::Muscl;
  s.muscl.limiter_k = f.limiter_k;
  s.q_inf = free_stream_state<D>(f.mach, degrees_to_radians(f.alpha_deg), 0.0, s.gas);
  set_limiter_scale<D>(s, conn, X, length_unit);
  return s;
}

// Switches the far-field point vortex on (farfield_vortex.hpp): the
// velocity per unit Γ at the centre of every far-field face of the grid X
// (node coordinates, 3 per node). Throws where the correction does not
// apply: 3D grids (a wing's far field sees a horseshoe vortex system, not a
// point vortex), Mach ≥ 1 (the subsonic vortex's β = √(1 − M²)).
template <int D>
void set_farfield_vortex(Scheme<D> &s, const Connectivity &conn, const std::vector<double> &X, const FlowSpec &f) {
  if (D != 2 || conn.dim != 2)
    throw std::runtime_error("-farfield_vortex: the point-vortex far field is a 2D correction (this grid is 3D)");
  if (!(f.mach < 1.0))
    throw std::runtime_error("-farfield_vortex: the point-vortex far field needs a subsonic free stream (Mach " +
                             std::to_string(f.mach) + ")");
  s.vortex.on = true;
  s.vortex.influence.assign(conn.faces.size(), {0.0, 0.0});
  for (std::size_t fi = conn.interior_faces; fi < conn.faces.size(); ++fi) {
    const Face &face = conn.faces[fi];
    if (face.boundary != int(BoundaryKind::FarField)) continue;
    const double c[2] = {0.5 * (X[3 * face.node[0]] + X[3 * face.node[1]]),
                         0.5 * (X[3 * face.node[0] + 1] + X[3 * face.node[1] + 1])};
    s.vortex.influence[fi] = vortex_influence(s.vortex.centre, c, f.mach, degrees_to_radians(f.alpha_deg));
  }
}

} // namespace sdeu
