// The kinematics behind the generalized aerodynamic forces: the virtual
// displacement of each mode at the wall faces, and how it changes when the
// body moves in another mode.
//
// Generalized force in mode i: the virtual work of the gauge wall loads,
//   Q_i(q, ξ) = Σ_f G_f(q, x(ξ)) · ∂x_f/∂ξ_i(ξ) / (q∞ A),   G_f = F_f − p∞ S_f,
// F_f the momentum part of the wall-face flux (p_w S_f plus the Roe
// dissipation, physics/loads.hpp), S_f pointing into the body, A = S_ref c_ref
// (mesh/reference_geometry.hpp; 1 in 2D), so that with rotations per radian
// and translations per c_ref every Q is a coefficient like C_M and C_L. The ambient p∞ is taken
// off because it acts on both sides of the skin: it does no work on the
// structure. Linearised about (q̄, ξ = 0) along mode j:
//   Q_ij = Σ_f [ δ_j G_f · h_i(f) + Ḡ_f · H_ij(f) ] / (q∞ A),
//   h_i = ∂x/∂ξ_i,  H_ij = ∂²x/∂ξ_i∂ξ_j  at ξ = 0.
// δ_j G_f is the tangent of the face load along mode j (the flow q̃ and the
// moving normals δS_f); H_ij carries the mean load along the change of mode
// i's virtual displacement when the body moves in mode j. A Hessian, H_ij is
// symmetric in i and j: Σ_f Ḡ_f·H_ij is the second variation of the work
// Σ_f Ḡ_f·x_f(ξ) of the frozen mean loads.
//
// The kinematic map x(ξ): the modes act in nested frames, outermost first
//   plunge (translation up) → pitch (rotation about the body-fixed axis) →
//   flap (shear of the flap part about the body-fixed hinge) → file modes
//   (surface deformations fixed to the material point),
// each outer mode o acting, about its axis a_o, on the body as the inner
// modes left it: x ↦ a_o + E_o(ξ_o)(x − a_o), E_o = I + ξ_o G_o + ½ξ_o² E_o'' ….
// G_o, the linear part of the mode (mode_linear_part), is the rotation
// generator for pitch (x̃ = (up, −(x − x_p)): G = [[0, 1], [−1, 0]] in the
// chord–up plane, E'' = G²), the shear for the flap (ũp = −(x − x_h) aft of
// the hinge, E = I + βG exactly, E'' = 0); plunge and file modes have none.
// Hence, per wall node (mean position x):
//   H_on(x) = H_no(x) = χ_o(x) G_o (x̃_n(x) − x̃_n(a_o))  for o outside n or o = n
// (o = n: G_o x̃_o(x) = G_o²(x − a_o) = E_o''(x − a_o), which is −(x − a_p) in
// the chord–up plane for pitch and zero for the shear, G² = 0),
// χ_o the region o moves (the flap part, x > x_h, for the flap), x̃_n(a_o) the
// displacement of o's axis in mode n (body_point_displacement: the rigid or
// flap field there; zero for a file mode, which moves no interior point —
// the same convention as the C_M reference point in lfd_solver.cpp).
// h and H at a face are the means over its nodes: the face moves with the
// mean of its nodes' x̃, which is exactly how the discretization moves it,
// and Σ_f S_f·(mean nodal δx) is exactly −δV of the polygon the wall bounds.
//
// Consequences (tests/test_generalized_force.cpp):
//  * rigid modes do no ambient work: Σ_f p∞ S_f·∂x_f/∂ξ_i = −p∞ ∂V/∂ξ_i and
//    V does not change in a rigid motion, so with H the Hessian of the map the
//    p∞ part of Q_ij (p∞ ∂²V/∂ξ_i∂ξ_j) vanishes whenever i or j is rigid —
//    exactly in 2D (in 3D to the non-planarity of the wall faces). A uniform
//    pressure p0 ≠ p∞ on the body gives Q_ij = 0 for the same pairs.
//  * Q_pitch(ξ) is C_M about the pitch axis moving with the body, so with
//    -pitch_axis = -moment_axis, Q_pitch,j = C̃_M of mode j (C_M's reference
//    point moves by x̃_j(a_p) too).
//  * Q_plunge(ξ) = F_up c_ref/(q∞A) (the p∞ S_f sum to zero on a closed wall), so
//    Q_plunge,j = δ(C_L cos α + C_D sin α), C̃_L at α = 0.
//  * among plunge and file modes H = 0 (also flap–flap: a shear is linear),
//    Q_ij is the tangent of Σ_f G_f·h_i with h_i fixed.
// Why both H_on and H_no: a rule that moved only the rotation modes' virtual
// displacements (a surface mode's h_i fixed in space while the body pitches)
// is no Hessian of any map; under it a uniform overpressure would do work on
// a surface mode when the body merely pitches (Q_file,pitch ≠ 0), whereas the
// volume change of a body-fixed deformation does not depend on the attitude.
// Signs: pitch per radian nose-up, plunge per chord up, flap per radian
// trailing edge down; Q_i > 0 when the loads do positive work in mode i
// (Q_pitch a nose-up moment, Q_plunge an upward force).
#pragma once

#include <cstddef>
#include <vector>

#include "mesh/motion_modes.hpp"

namespace sdeu {

// Linear part of a mode about its axis: x̃(p) = G (p − axis) where the mode
// acts (p_x > region_x0: the flap part; everywhere for pitch).
struct ModeLinearPart {
  bool present = false; // false: a translation or a surface mode
  double G[3][3] = {};
  double axis[3] = {};
  double region_x0 = -1e300;
};

ModeLinearPart mode_linear_part(const MotionMode &m, int dim);

// Nesting of the frames, outermost 0: plunge, pitch, flap, file.
int mode_frame(const MotionMode &m);

// Displacement of a body-fixed point off the surface (an axis, a moment
// reference point) in mode m: the rigid-body or flap field; zero for a file
// mode.
void body_point_displacement(const MotionMode &m, int dim, const double *p, double *d);

struct GafWeights {
  std::vector<std::vector<double>> h;              // h[i][D·k + d], k over the faces asked for
  std::vector<std::vector<std::vector<double>>> H; // H[j][i][D·k + d] = ∂²x/∂ξ_i∂ξ_j, H[j][i] = H[i][j]
};

// h and H of all modes at the given (wall) faces, from the wall nodes' mean
// positions X.
GafWeights gaf_weights(const Connectivity &conn, const std::vector<double> &X, const std::vector<MotionMode> &modes,
                       const std::vector<std::size_t> &faces);

} // namespace sdeu
