#include "mesh/reference_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mesh/geometry.hpp"

namespace sdeu {

ReferenceGeometry make_reference_geometry(const Connectivity &conn, const std::vector<double> &X, double chord,
                                          double area) {
  ReferenceGeometry r;
  if (conn.dim == 2) {
    if (chord > 0.0) r.chord = chord;
    r.area = area > 0.0 ? area : r.chord; // per unit span
    return r;
  }
  std::vector<int> wall;
  double projected = 0.0; // Σ |S_z| over the wall faces
  {
    std::vector<char> on(conn.nodes, 0);
    for (std::size_t fi = conn.interior_faces; fi < conn.faces.size(); ++fi) {
      const Face &f = conn.faces[fi];
      if (f.boundary != int(BoundaryKind::Wall)) continue;
      projected += std::abs(face_area_vector(conn, f, X.data())[2]);
      for (int a = 0; a < 4; ++a) on[f.node[a]] = 1;
    }
    for (std::size_t n = 0; n < conn.nodes; ++n)
      if (on[n]) wall.push_back(int(n));
  }
  if (wall.empty() && (chord <= 0.0 || area <= 0.0))
    throw std::runtime_error("the grid has no wall to take the reference chord and area from: give -ref_chord and -ref_area");
  if (!wall.empty()) {
    double ymin = 1e300, ymax = -1e300, xmin = 1e300, xmax = -1e300, zmin = 1e300, zmax = -1e300;
    for (int n : wall) {
      ymin = std::min(ymin, X[3 * n + 1]), ymax = std::max(ymax, X[3 * n + 1]);
      xmin = std::min(xmin, X[3 * n]), xmax = std::max(xmax, X[3 * n]);
      zmin = std::min(zmin, X[3 * n + 2]), zmax = std::max(zmax, X[3 * n + 2]);
    }
    // the root plane: wall nodes within round-off of y_min (the size of the wall sets the scale)
    const double tol = 1e-9 * std::max({xmax - xmin, ymax - ymin, zmax - zmin});
    double le = 1e300, te = -1e300;
    for (int n : wall) {
      if (X[3 * n + 1] > ymin + tol) continue;
      if (X[3 * n] < le) le = X[3 * n], r.z_le = X[3 * n + 2];
      te = std::max(te, X[3 * n]);
    }
    r.x_le = le;
    r.chord = te - le;
  }
  if (chord > 0.0) r.chord = chord;
  r.area = area > 0.0 ? area : 0.5 * projected;
  if (!(r.chord > 0.0) || !(r.area > 0.0))
    throw std::runtime_error("degenerate reference geometry (chord " + std::to_string(r.chord) + ", area " +
                             std::to_string(r.area) + "): give -ref_chord and -ref_area");
  return r;
}

} // namespace sdeu
