// Grid-motion modes: the surface displacement of a structural mode and the
// grid perturbation x̃ that carries it into the field (Eq. 6: x = x̄ + x̃ e^{ikτ}).
//
// Modes, per unit amplitude (axes: x downstream; "up" is y in 2D, z in 3D;
// in 3D the span is y and pitch is about a spanwise axis):
//   pitch  : rotation nose-up about (x_p, 0), per radian: x̃ = (up, −(x − x_p))
//   plunge : translation up, per chord
//   flap   : trailing-edge flap about the hinge x_h, per radian, sheared
//            (ũp = −(x − x_h) for x > x_h, continuous at the hinge)
//   file   : any surface mode, displacement given at surface points
//            (text file "x y [z] dx dy [dz]"; nearest-point transfer to the
//            wall nodes)
//
// Grid perturbation (-lfd_deformation):
//   blend : x̃(p) = φ(d/R) Σ_w ω_w(p) x̃_w / Σ_w ω_w(p), Shepard interpolation of
//           the wall-node displacements (ω = 1/|p − x_w|³) times a smooth decay
//           φ(s) = 1 − 3s² + 2s³ (s ≤ 1) of the wall distance d over R, so the
//           far field stays put. Topology-free: works for C-, H- and 3D grids.
//   rigid : the whole grid moves with the rigid-body field (pitch, plunge).
#pragma once

#include <string>
#include <vector>

#include "mesh/connectivity.hpp"

namespace sdeu {

enum class ModeKind { Pitch, Plunge, Flap, File };

struct MotionMode {
  std::string name; // as given: pitch, plunge, flap, file:PATH
  ModeKind kind = ModeKind::Pitch;
  double pitch_axis = 0.25; // x/c
  double flap_hinge = 0.75; // x/c
  std::string file;
  // file modes: surface points and displacements (3 per point)
  std::vector<double> points, displacements;
};

enum class Deformation { Blend, Rigid };

struct DeformationOptions {
  Deformation kind = Deformation::Blend;
  double decay_radius = 10.0; // R of the blend, chords
};

MotionMode parse_mode(const std::string &name, double pitch_axis, double flap_hinge);

// Displacement of a point of the body (rigid-body field for pitch and
// plunge; flap shear; file modes: nearest given point).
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
