// Grid-motion modes: the surface displacement of a structural mode and the
// grid perturbation x̃ that carries it into the field (Eq. 6: x = x̄ + x̃ e^{ikτ}).
//
// Modes, per unit amplitude (axes: x downstream; "up" is y in 2D, z in 3D;
// in 3D the span is y and pitch is about a spanwise axis). Axes and hinges
// are given in c_ref from the root leading edge (mesh/reference_geometry.hpp;
// x/c on the unit chord in 2D) and kept here in grid coordinates:
//   pitch  : rotation nose-up about the spanwise axis through (x_p, up_p),
//            per radian: x̃ = (up − up_p, −(x − x_p))
//   plunge : translation up, per c_ref
//   flap   : trailing-edge flap about the hinge x_h, per radian, sheared
//            (ũp = −(x − x_h) for x > x_h, continuous at the hinge)
//   file   : any surface mode (wing bending, torsion), displacement given at
//            points (text file "x y [z] dx dy [dz]", grid units), carried to
//            the wall nodes by a polyharmonic spline with an affine part
//            (surface_interpolation.hpp: exact for rigid-body fields)
//
// Grid perturbation (-lfd_deformation):
//   blend : x̃(p) = φ(d/R_d) Σ_i w_i x̃_i / Σ_i w_i over the k = kBlendNeighbours
//           (16) nearest wall nodes i (a kd-tree), with the Franke–Little weights
//           w_i = ((R − r_i)₊/(R r_i))², R the distance of the (k+1)-th
//           nearest: a wall node leaves the k nearest exactly where its
//           weight is zero, so x̃ is continuous in p. φ(s) = 1 − 3s² + 2s³
//           (s ≤ 1) of the wall distance d over the decay radius R_d, so the
//           far field stays put. Cost O(nodes · k log(wall nodes)), where a
//           Shepard sum over all wall nodes costs nodes × wall nodes.
//           Topology-free: works for C-, H-, CGNS and 3D grids.
//   rigid : the whole grid moves with the rigid-body field (pitch, plunge).
#pragma once

#include <string>
#include <vector>

#include "mesh/connectivity.hpp"
#include "mesh/reference_geometry.hpp"
#include "mesh/surface_interpolation.hpp"

namespace sdeu {

enum class ModeKind { Pitch, Plunge, Flap, File };

struct MotionMode {
  std::string name; // as given: pitch, plunge, flap, file:PATH
  ModeKind kind = ModeKind::Pitch;
  double pitch_axis = 0.25;   // x_p (grid units)
  double pitch_axis_up = 0.0; // up_p
  double flap_hinge = 0.75;   // x_h
  double plunge_scale = 1.0;  // c_ref: plunge per reference chord
  std::string file;
  // file modes: surface points and displacements (3 per point), and their spline
  std::vector<double> points, displacements;
  SurfaceInterpolant shape;
};

// wall nodes whose displacements blend into each grid node: on a structured
// wall the first ring of neighbours (8) and part of the second, enough for a
// smooth blend; the cost of a query grows with k (bench_core_deformation)
constexpr int kBlendNeighbours = 16;

enum class Deformation { Blend, Rigid };

struct DeformationOptions {
  Deformation kind = Deformation::Blend;
  double decay_radius = 10.0; // R of the blend, chords
};

// pitch_axis, flap_hinge: x in grid units, the axis at up = 0, plunge per unit length
MotionMode parse_mode(const std::string &name, double pitch_axis, double flap_hinge);
// the same with the axis and hinge in c_ref from the root leading edge
// (ref.station), the axis through the root leading edge's up, plunge per c_ref
MotionMode parse_mode(const std::string &name, const ReferenceGeometry &ref, double pitch_axis, double flap_hinge);

// Displacement of a point of the body (rigid-body field for pitch and
// plunge; flap shear; file modes: the spline of the given points).
void mode_displacement(const MotionMode &m, int dim, const double *p, double *d);

// Global ids of the nodes on wall faces.
std::vector<int> wall_nodes(const Connectivity &conn);

// x̃ for every grid node (3 values per node, global numbering).
std::vector<double> grid_perturbation(const Connectivity &conn, const std::vector<double> &X, const MotionMode &m,
                                      const DeformationOptions &opt);
// The same for several modes at once: the blending weights, which depend on
// the grid only, are computed once for all of them.
std::vector<std::vector<double>> grid_perturbations(const Connectivity &conn, const std::vector<double> &X,
                                                   const std::vector<MotionMode> &modes, const DeformationOptions &opt);

} // namespace sdeu
