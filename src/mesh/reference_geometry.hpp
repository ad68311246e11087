// Reference geometry of a case: the lengths and the point that make loads,
// modes and reduced frequencies non-dimensional. Computed once from the grid
// (make_reference_geometry) and passed down; no global state.
//
//   c_ref  -ref_chord   default: the root chord, the x-extent of the wall
//                       nodes on the root plane y = y_min of the wall (3D);
//                       1 in 2D (the grids are in chords)
//   S_ref  -ref_area    default: the half-wing planform area, the wall area
//                       projected on the x–y plane over 2 (upper and lower
//                       skins each project the planform); 2D: c_ref × unit span
//   (x_LE, z_LE)        the root leading edge, the wall node of least x on the
//                       root plane (3D); (0, 0) in 2D
// Chordwise stations given "in c_ref from the root leading edge" (moment
// axis, pitch axis, flap hinge) are at x = x_LE + value·c_ref, z = z_LE. In 2D
// this is today's x/c on the unit chord. Coefficients:
//   C_L = L/(q∞ S_ref), C_D = D/(q∞ S_ref), C_M = M/(q∞ S_ref c_ref),
// reduced frequency k_red = ω c_ref/U∞. A uniform scaling and translation of
// the grid with the same options leaves every coefficient unchanged.
#pragma once

#include <vector>

#include "mesh/connectivity.hpp"

namespace sdeu {

struct ReferenceGeometry {
  double chord = 1.0;           // c_ref
  double area = 1.0;            // S_ref
  double x_le = 0.0, z_le = 0.0; // root leading edge (x, up)

  // x of a chordwise station given in c_ref from the root leading edge
  double station(double value) const { return x_le + value * chord; }
  // ω in units of a∞/(grid length) for the reduced frequency k = ω c_ref/U∞
  double omega(double k_red, double mach) const { return k_red * mach / chord; }
};

// `chord`, `area`: the options' values, ≤ 0 for the defaults above. Throws
// if a default is asked for and the grid has no wall to take it from.
ReferenceGeometry make_reference_geometry(const Connectivity &conn, const std::vector<double> &X, double chord = 0.0,
                                          double area = 0.0);

} // namespace sdeu
