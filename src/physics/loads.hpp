// Aerodynamic loads from the wall faces of the discretization itself: the
// momentum part of each wall-face flux (the Roe flux of the mirror pair, i.e.
// the wall pressure times the face area vector, boundary_state.hpp) is the
// force of the fluid on the body through that face. Loads are therefore the
// same function of (q, x, ẋ) as the residual, and the frequency domain gets
// their first harmonics by differentiating this code.
//
// Coefficients on the reference geometry (mesh/reference_geometry.hpp: S_ref,
// c_ref; 2D: per unit span, S_ref = c_ref = 1 by default), q∞ = ½ρ∞U∞² = ½M²
// (ρ∞ = a∞ = 1):
//   C_L = F·e_lift / (q∞ S_ref),  C_D = F·e_drag / (q∞ S_ref)  (e_drag along the free stream)
//   C_M = moment about (x_m, up_m), positive nose-up (clockwise in the x–y
//         plane with x downstream and y up), / (q∞ S_ref c_ref)
// In 3D the lift axis is z and the span y; the same formulas hold in the x–z
// plane, the moment about the spanwise axis through (x_m, z_m).
#pragma once

#include <type_traits>
#include <vector>

#include "physics/residual.hpp"

namespace sdeu {

// x with tangent dx for the one-derivative AD type, x otherwise.
template <class T> T make_tangent(double x, double dx) {
  if constexpr (std::is_same_v<T, double>) {
    (void)dx;
    return x;
  } else {
    T t(x);
    t.derivatives().resize(1);
    t.derivatives()[0] = dx;
    return t;
  }
}

template <class T> struct Loads {
  T CL, CD, CM;
};

struct LoadAxes {
  double alpha = 0.0;       // radians: lift ⟂ and drag ∥ to the free stream
  double moment_axis = 0.25; // x of the moment reference point (grid units)
  double q_inf = 0.5;       // dynamic pressure, ½M²
  double ref_area = 1.0;    // S_ref (2D: c_ref × unit span)
  double ref_chord = 1.0;   // c_ref
  double reference_up = 0.0; // "up" coordinate of the moment reference point
};

// Wall pressure of face f from its flux: p_w = F_mom·S/|S|². Returns the
// force vector F_mom.
template <int D, class T>
Vector<T, D> wall_force(const Scheme<D> &s, const Face &f, const Geometry<T> &g, std::size_t fi, const T *q) {
  const State<T, D> F = face_flux<D, T>(s, f, g, fi, q, T(0.0)); // a wall face: no far-field state
  Vector<T, D> force;
  for (int d = 0; d < D; ++d) force[d] = F[kMomentum + d];
  return force;
}

// `dref`, if given, is the tangent of the moment reference point (D
// values): the reference point moves with the body (body-fixed moment axis).
template <int D, class T>
Loads<T> integrate_loads(const Connectivity &conn, const Scheme<D> &s, const Geometry<T> &g, const T *X, const T *q,
                         const LoadAxes &axes, const double *dref = nullptr) {
  const int up = up_axis<D>();
  T Fx = T(0.0), Fy = T(0.0), Mz = T(0.0);
  T xref = T(axes.moment_axis), yref = T(axes.reference_up);
  if (dref) {
    xref = make_tangent<T>(axes.moment_axis, dref[0]);
    yref = make_tangent<T>(axes.reference_up, dref[up]);
  }
  for (std::size_t fi = conn.interior_faces; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    if (f.boundary != int(BoundaryKind::Wall) || std::abs(value(g.area[fi][up])) + std::abs(value(g.area[fi][0])) == 0.0)
      continue;
    const Vector<T, D> F = wall_force<D, T>(s, f, g, fi, q);
    // face centre
    T xc = T(0.0), yc = T(0.0);
    const int nn = conn.face_nodes();
    for (int a = 0; a < nn; ++a) {
      xc += X[3 * f.node[a]] / T(double(nn));
      yc += X[3 * f.node[a] + up] / T(double(nn));
    }
    Fx += F[0];
    Fy += F[up];
    Mz += (xc - xref) * F[up] - (yc - yref) * F[0];
  }
  const double ca = std::cos(axes.alpha), sa = std::sin(axes.alpha);
  Loads<T> L;
  const T qS = T(axes.q_inf * axes.ref_area);
  L.CL = (Fy * T(ca) - Fx * T(sa)) / qS;
  L.CD = (Fx * T(ca) + Fy * T(sa)) / qS;
  L.CM = -Mz / (qS * T(axes.ref_chord));
  return L;
}

} // namespace sdeu
