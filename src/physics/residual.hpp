// The spatial residual R(q; x, ẋ) of the cell-centred finite-volume scheme:
//
//   d(V q)/dt + R = 0,   R_c = Σ_{faces f of c} ± F_f                    (Eq. 12, nonlinear)
//
// F_f is the Roe flux (roe_flux.hpp) between MUSCL face states
// (muscl.hpp) on interior faces, and between the interior cell state and the
// boundary state (boundary_state.hpp) on boundary faces. The face loop is the
// only place that knows the stencil; it never looks at topology, which the
// connectivity has already turned into (LL, L, R, RR) cell ids.
//
// Templated on the scalar: double for the residual, AD types for the grid
// sensitivities (x and ẋ enter only through Geometry<T>).
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "mesh/connectivity.hpp"
#include "mesh/geometry.hpp"
#include "physics/boundary_state.hpp"
#include "physics/farfield_vortex.hpp"
#include "physics/muscl.hpp"
#include "physics/roe_flux.hpp"

namespace sdeu {

template <int D> struct Scheme {
  Gas gas;
  RoeOptions roe;
  MusclOptions muscl;
  State<double, D> q_inf;
  std::vector<State<double, D>> limiter_eps; // ε of the van Albada limiter per face (muscl.hpp)
  FarFieldVortex vortex;                      // 2D far-field point vortex (farfield_vortex.hpp)
};

// ε_f = max((K h_f)³ q_ref², floor), q_ref = (ρ∞, a∞ρ∞ per momentum
// component, e∞): one fixed number per face and variable, from the reference
// grid. h_f is the spacing of the grid line the face's reconstruction runs
// along (Eq. 17): the distance between the centroids of L and R (twice the
// distance from L's centroid to the face centre at a boundary), in units of
// `length_unit` (c_ref) so that the scheme does not depend on the grid's
// length unit. Symmetric in L and R, so the discrete equations do not depend
// on the index orientation of a block (CGNS blocks come in any); and the same
// on an extruded grid as in 2D (the spanwise layer depth does not enter the
// in-plane faces), so a constant-section wing is the 2D scheme exactly.
template <int D>
void set_limiter_scale(Scheme<D> &s, const Connectivity &conn, const std::vector<double> &X, double length_unit) {
  s.limiter_eps.resize(conn.faces.size());
  State<double, D> qref;
  qref[kDensity] = 1.0;
  for (int d = 0; d < D; ++d) qref[kMomentum + d] = 1.0;
  qref[energy_index<D>()] = s.q_inf[energy_index<D>()];
  for (std::size_t f = 0; f < conn.faces.size(); ++f) {
    const Face &fc = conn.faces[f];
    const Point<double> cL = cell_centroid(conn, std::size_t(fc.cell[1]), X.data());
    Point<double> cR{{0.0, 0.0, 0.0}};
    double scale = 1.0;
    if (fc.cell[2] != kNoCell) {
      cR = cell_centroid(conn, std::size_t(fc.cell[2]), X.data());
    } else { // the face centre, and twice the distance to it
      for (int a = 0; a < conn.face_nodes(); ++a)
        for (int d = 0; d < 3; ++d) cR[d] += X[3 * fc.node[a] + d] / conn.face_nodes();
      scale = 2.0;
    }
    double h2 = 0.0;
    for (int d = 0; d < 3; ++d) h2 += (cR[d] - cL[d]) * (cR[d] - cL[d]);
    const double h = scale * std::sqrt(h2) / length_unit;
    const double kh3 = std::pow(s.muscl.limiter_k * h, 3);
    for (int m = 0; m < D + 2; ++m) s.limiter_eps[f][m] = std::max(kh3 * qref[m] * qref[m], s.muscl.epsilon_floor);
  }
}

template <int D, class T, class Tq> State<T, D> promote_state(const State<Tq, D> &a) {
  State<T, D> b;
  for (int m = 0; m < D + 2; ++m) b[m] = T(a[m]);
  return b;
}

// The state the far-field condition of face fi takes as its free stream:
// q∞, or q∞ plus the point vortex of circulation `gamma`.
template <int D, class T> State<T, D> far_stream(const Scheme<D> &s, std::size_t fi, const T &gamma) {
  State<T, D> q;
  if constexpr (D == 2)
    if (s.vortex.on) return vortex_free_stream<T>(s.q_inf, s.vortex.influence[fi], gamma, s.gas);
  for (int m = 0; m < D + 2; ++m) q[m] = T(s.q_inf[m]);
  return q;
}

template <int D, class T> State<T, D> load_state(const T *q, int cell) {
  State<T, D> s;
  for (int m = 0; m < D + 2; ++m) s[m] = q[(D + 2) * cell + m];
  return s;
}

// Flux through one face (already multiplied by its area), from L to R.
// qLL / qRR may be null where the grid line ends; qR is null on a boundary.
// The cell states may be of another scalar Tq than the geometry and the
// result (T): the motion sources differentiate the flux with respect to the
// face metrics only, and reconstruct the face states in double.
// `q_far` is the free-stream state the far-field condition sees at this face
// (far_stream: the free stream, or with the point-vortex correction the
// vortex's flow there); other faces ignore it.
// The face's area |S|, unit normal n = S/|S| and normal grid speed v_n.
template <int D, class T> struct FaceFrame {
  T area;
  Vector<T, D> n;
  T v_n;
};

template <int D, class T> FaceFrame<D, T> face_frame(const Point<T> &S, const T &grid_flux) {
  using std::sqrt;
  FaceFrame<D, T> fr;
  T a2 = S[0] * S[0];
  for (int d = 1; d < D; ++d) a2 += S[d] * S[d];
  fr.area = sqrt(a2);
  for (int d = 0; d < D; ++d) fr.n[d] = S[d] / fr.area;
  fr.v_n = grid_flux / fr.area;
  return fr;
}

template <int D, class T, class Tq = T>
State<T, D> face_flux(const Scheme<D> &s, int boundary, const State<Tq, D> *qLL, const State<Tq, D> &qL,
                      const State<Tq, D> *qR, const State<Tq, D> *qRR, const Point<T> &S, const T &grid_flux,
                      const State<double, D> &eps, const State<T, D> &q_far) {
  const FaceFrame<D, T> fr = face_frame<D, T>(S, grid_flux);
  const T &area = fr.area, &v_n = fr.v_n;
  const Vector<T, D> &n = fr.n;

  auto promote = [](const State<Tq, D> &a) { return promote_state<D, T>(a); };
  State<T, D> q_left, q_right;
  if (qR) {
    q_left = promote(qLL ? muscl_face_state<D>(*qLL, qL, *qR, s.muscl, eps) : muscl_face_state_one_sided<D>(qL, *qR, s.muscl));
    q_right = promote(qRR ? muscl_face_state<D>(*qRR, *qR, qL, s.muscl, eps) : muscl_face_state_one_sided<D>(*qR, qL, s.muscl));
  } else if (boundary == int(BoundaryKind::FarField)) {
    q_left = promote(qL);
    q_right = far_field_state<D>(q_left, q_far, n, v_n, s.gas);
  } else {
    // walls: the state extrapolated to the wall (second-order wall pressure);
    // symmetry planes: the cell state, whose mirror is the symmetric ghost
    q_left = promote(boundary == int(BoundaryKind::Wall) ? wall_face_state<D>(qLL, qL, s.muscl) : qL);
    q_right = slip_wall_state<D>(q_left, n, v_n, s.gas);
  }
  State<T, D> F = roe_flux<D>(q_left, q_right, n, v_n, s.gas, s.roe);
  for (int m = 0; m < D + 2; ++m) F[m] *= area;
  return F;
}

// The circulation Γ = L/(ρ∞U∞) of the far-field vortex, L the force on the
// wall normal to the free stream, integrated from the same wall-face fluxes
// as the loads (loads.hpp). wall_circulation is one wall face's share.
template <int D, class T, class Tq = T>
T wall_circulation(const Scheme<D> &s, const Point<T> &S, const T &grid_flux, const State<double, D> &eps,
                   const State<Tq, D> *qLL, const State<Tq, D> &qL) {
  const int up = up_axis<D>();
  const double rho = s.q_inf[kDensity], ux = s.q_inf[kMomentum] / rho, uup = s.q_inf[kMomentum + up] / rho;
  const double ru2 = rho * (ux * ux + uup * uup);
  const State<T, D> F = face_flux<D, T, Tq>(s, int(BoundaryKind::Wall), qLL, qL, nullptr, nullptr, S, grid_flux, eps,
                                            promote_state<D, T>(s.q_inf));
  // (F_up u_x − F_x u_up)/(ρ∞ U∞²)
  return T(-uup / ru2) * F[kMomentum] + T(ux / ru2) * F[kMomentum + up];
}

// Zero without the vortex correction.
template <int D, class T>
T circulation(const Connectivity &conn, const Scheme<D> &s, const Geometry<T> &g, const T *q) {
  T gamma = T(0.0);
  if (!s.vortex.on) return gamma;
  for (std::size_t fi = conn.interior_faces; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    if (f.boundary != int(BoundaryKind::Wall)) continue;
    const State<T, D> qL = load_state<D>(q, f.cell[1]);
    State<T, D> qLL;
    if (f.cell[0] != kNoCell) qLL = load_state<D>(q, f.cell[0]);
    gamma += wall_circulation<D, T>(s, g.area[fi], g.grid_flux[fi], s.limiter_eps[fi],
                                    f.cell[0] != kNoCell ? &qLL : nullptr, qL);
  }
  if (s.vortex.sum_over_ranks) {
    // a distributed problem: this rank's wall faces are a share of Γ's sum
    // (derivatives of Γ are not reduced: no distributed caller needs them yet)
    if constexpr (std::is_same_v<T, double>) gamma = s.vortex.sum_over_ranks(gamma);
    else throw std::logic_error("circulation: the derivatives of a distributed circulation are not reduced over ranks");
  }
  return gamma;
}

// The flux of face fi of the grid; `gamma` is the circulation the far-field
// vortex carries (circulation(), farfield_vortex.hpp; ignored without it).
template <int D, class T>
State<T, D> face_flux(const Scheme<D> &s, const Face &f, const Geometry<T> &g, std::size_t fi, const T *q,
                      const T &gamma) {
  const State<T, D> qL = load_state<D>(q, f.cell[1]);
  State<T, D> qLL, qR, qRR;
  if (f.cell[0] != kNoCell) qLL = load_state<D>(q, f.cell[0]);
  if (f.cell[2] != kNoCell) qR = load_state<D>(q, f.cell[2]);
  if (f.cell[3] != kNoCell) qRR = load_state<D>(q, f.cell[3]);
  return face_flux<D>(s, f.boundary, f.cell[0] != kNoCell ? &qLL : nullptr, qL, f.cell[2] != kNoCell ? &qR : nullptr,
                      f.cell[3] != kNoCell ? &qRR : nullptr, g.area[fi], g.grid_flux[fi], s.limiter_eps[fi],
                      far_stream<D, T>(s, fi, gamma));
}

// R = Σ face fluxes, for all cells. q and R hold NV = D+2 values per cell.
template <int D, class T>
void residual(const Connectivity &conn, const Scheme<D> &s, const Geometry<T> &g, const T *q, T *R) {
  constexpr int NV = D + 2;
  for (std::size_t i = 0; i < conn.cells * NV; ++i) R[i] = T(0.0);
  // the far-field vortex's circulation from the wall fluxes of this very q
  // and grid: R stays one function of (q; x, ẋ) with it
  const T gamma = circulation<D, T>(conn, s, g, q);
  for (std::size_t fi = 0; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    const State<T, D> F = face_flux<D>(s, f, g, fi, q, gamma);
    for (int m = 0; m < NV; ++m) R[NV * f.cell[1] + m] += F[m];
    if (f.cell[2] != kNoCell)
      for (int m = 0; m < NV; ++m) R[NV * f.cell[2] + m] -= F[m];
  }
}

template <int D> std::vector<double> uniform_state(const Connectivity &conn, const State<double, D> &q0) {
  std::vector<double> q(conn.cells * (D + 2));
  for (std::size_t c = 0; c < conn.cells; ++c)
    for (int m = 0; m < D + 2; ++m) q[(D + 2) * c + m] = q0[m];
  return q;
}

} // namespace sdeu
