// Finite-volume metrics from node coordinates, Eqs. 4–5 and 7–8 in discrete
// form: face area vectors S_f (the paper's Jξ_x, Jξ_y, Jξ_z at a face), cell
// volumes V (the paper's J) and the grid fluxes ẋ_f·S_f (the paper's Jξ_t
// with the sign of Eq. 4 folded into the flux).
//
// Templated on the scalar so that the sensitivities of every metric to the
// grid (the perturbation metrics of Eq. 8) come from AD of this same code.
//
// 2D: a face is an edge a→b, S = (y_b − y_a, −(x_b − x_a)) per unit depth; the
// volume is the shoelace area. Grid flux: mean edge-node velocity · S, which
// is exactly dV/dt of the polygon, so the geometric conservation law
// dV/dt = Σ_f ẋ_f·S_f holds to round-off on any moving or deforming grid.
// 3D: a face is the bilinear patch x(u,v) = a + b u + c v + d uv through its
// nodes p0..p3 (b = p1 − p0, c = p3 − p0, d = p0 − p1 + p2 − p3), whose normal
// x_u × x_v = b×c + u b×d + v d×c is linear in (u, v). Hence
//   S = ∫ x_u × x_v dudv = ½(p2 − p0)×(p3 − p1)              (exact),
//   ∫ x·(x_u × x_v) dudv = x̄·S  (the extra terms are b·(b×d) = … = 0), so
//   V = ⅓ Σ_f x̄_f·S_f is the exact volume of the hexahedron with bilinear faces,
// and with the node velocities interpolated bilinearly, ẋ = A + B u + C v + D uv,
//   g = ∫ ẋ·(x_u × x_v) dudv = v̄·S + (B/12 + D/24)·(b×d) + (C/12 + D/24)·(d×c),
// v̄ the mean node velocity. By Reynolds' theorem Σ_f g_f = dV/dt exactly:
// the GCL holds to round-off on any deforming 3D grid, and AD of g gives the
// frequency domain a motion source that vanishes in a uniform flow. For a
// planar parallelogram (d = 0) g reduces to v̄·S.
#pragma once

#include <vector>

#include "mesh/connectivity.hpp"
#include "physics/scalar.hpp"

namespace sdeu {

template <class T> using Point = StaticVector<T, 3>;

template <class T> Point<T> node_point(const T *X, int n) { return Point<T>{{X[3 * n], X[3 * n + 1], X[3 * n + 2]}}; }

template <class T> Point<T> cross3(const T *a, const T *b) {
  return Point<T>{{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

template <class T> Point<T> face_area_vector(const Connectivity &conn, const Face &f, const T *X) {
  if (conn.dim == 2) {
    const Point<T> a = node_point(X, f.node[0]), b = node_point(X, f.node[1]);
    return Point<T>{{T(b[1] - a[1]), T(-(b[0] - a[0])), T(0.0)}};
  }
  const Point<T> a = node_point(X, f.node[0]), b = node_point(X, f.node[1]), c = node_point(X, f.node[2]),
                 d = node_point(X, f.node[3]);
  const T d1[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const T d2[3] = {d[0] - b[0], d[1] - b[1], d[2] - b[2]};
  Point<T> S = cross3<T>(d1, d2);
  for (int k = 0; k < 3; ++k) S[k] *= T(0.5);
  return S;
}

// ẋ_f · S_f: volume swept per unit time by the face (exact for the bilinear
// face with bilinear velocity, see the header).
template <class T> T face_grid_flux(const Connectivity &conn, const Face &f, const Point<T> &S, const T *X,
                                    const T *Xdot) {
  if (!Xdot) return T(0.0);
  const int nn = conn.face_nodes();
  T v[3] = {T(0.0), T(0.0), T(0.0)};
  for (int a = 0; a < nn; ++a)
    for (int d = 0; d < 3; ++d) v[d] += Xdot[3 * f.node[a] + d];
  T g = (v[0] * S[0] + v[1] * S[1] + v[2] * S[2]) / T(double(nn));
  if (conn.dim == 2) return g;
  // the twist terms of the bilinear face: (B/12 + D/24)·(b×d) + (C/12 + D/24)·(d×c)
  const int *n = f.node.data();
  T b[3], c[3], d[3], wb[3], wc[3];
  for (int k = 0; k < 3; ++k) {
    const T x0 = X[3 * n[0] + k], x1 = X[3 * n[1] + k], x2 = X[3 * n[2] + k], x3 = X[3 * n[3] + k];
    const T v0 = Xdot[3 * n[0] + k], v1 = Xdot[3 * n[1] + k], v2 = Xdot[3 * n[2] + k], v3 = Xdot[3 * n[3] + k];
    b[k] = x1 - x0, c[k] = x3 - x0, d[k] = x0 - x1 + x2 - x3;
    const T D = v0 - v1 + v2 - v3;
    wb[k] = (v1 - v0) / T(12.0) + D / T(24.0);
    wc[k] = (v3 - v0) / T(12.0) + D / T(24.0);
  }
  const Point<T> bd = cross3<T>(b, d), dc = cross3<T>(d, c);
  for (int k = 0; k < 3; ++k) g += wb[k] * bd[k] + wc[k] * dc[k];
  return g;
}

template <class T> T cell_volume(const Connectivity &conn, std::size_t c, const T *X) {
  const auto &cn = conn.cell_nodes[c];
  if (conn.dim == 2) {
    T a = T(0.0);
    for (int k = 0; k < 4; ++k) {
      const int p = cn[k], q = cn[(k + 1) % 4];
      a += X[3 * p] * X[3 * q + 1] - X[3 * q] * X[3 * p + 1];
    }
    return T(0.5) * a;
  }
  // ⅓ Σ_f x̄_f · S_f over the six outward faces (divergence theorem for x).
  static constexpr int kSide[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                      {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
  T vol = T(0.0);
  for (int s = 0; s < 6; ++s) {
    Face f;
    for (int a = 0; a < 4; ++a) f.node[a] = cn[kSide[s][a]];
    const Point<T> S = face_area_vector(conn, f, X);
    for (int d = 0; d < 3; ++d) {
      T xm = T(0.0);
      for (int a = 0; a < 4; ++a) xm += X[3 * f.node[a] + d];
      vol += T(0.25) * xm * S[d];
    }
  }
  return vol / T(3.0);
}

template <class T> Point<T> cell_centroid(const Connectivity &conn, std::size_t c, const T *X) {
  const int nc = conn.corners();
  Point<T> p{{T(0.0), T(0.0), T(0.0)}};
  for (int a = 0; a < nc; ++a)
    for (int d = 0; d < 3; ++d) p[d] += X[3 * conn.cell_nodes[c][a] + d] / T(double(nc));
  return p;
}

// Metrics of a grid state (x, ẋ): everything the face loop needs.
template <class T> struct Geometry {
  std::vector<Point<T>> area;   // S_f per face
  std::vector<T> grid_flux;     // ẋ_f · S_f per face
  std::vector<T> volume;        // V per cell
};

// `boundary_only`: the metrics of the boundary faces alone (what the loads
// read), the interior faces' left zero and no volumes.
template <class T>
Geometry<T> compute_geometry(const Connectivity &conn, const T *X, const T *Xdot = nullptr, bool boundary_only = false) {
  Geometry<T> g;
  g.area.resize(conn.faces.size());
  g.grid_flux.resize(conn.faces.size());
  for (std::size_t f = boundary_only ? conn.interior_faces : 0; f < conn.faces.size(); ++f) {
    g.area[f] = face_area_vector(conn, conn.faces[f], X);
    g.grid_flux[f] = face_grid_flux(conn, conn.faces[f], g.area[f], X, Xdot);
  }
  if (boundary_only) return g;
  g.volume.resize(conn.cells);
  for (std::size_t c = 0; c < conn.cells; ++c) g.volume[c] = cell_volume(conn, c, X);
  return g;
}

} // namespace sdeu
