// Spanwise sections of a wing: the wall surface cut by the plane y = y_η.
//
// Topology-free: every wall face (a bilinear quad given by its four nodes)
// whose edges straddle the plane contributes the segment between the two
// points where its edges cross it. The edges of a bilinear face are straight,
// so the end points are exact; the segment is the chord of the (hyperbolic)
// trace of the face in the plane, exact whenever y varies linearly across the
// face (extruded and straight-tapered grids). No assumption is made that a
// grid line lies at the station.
//
// Stations are fractions η of the wall's spanwise extent:
//   y_η = y_root + η (y_tip − y_root),  y_root/y_tip = min/max y of the wall nodes,
// i.e. y = η s on a half wing with its root at the symmetry plane y = 0
// (s the semispan). A node exactly in the plane counts as outboard of it
// (the segment then lies on the inboard edge of the outboard face), except at
// η = 1, where it counts as inboard (the tip edge of the last face row).
// Each segment therefore appears once, also on a grid line.
//
// Each end point is stored as (node a, node b, t): x = (1 − t) x_a + t x_b,
// so the same material points can be evaluated on a moved or perturbed grid
// (the section of the lfd moves with the body; its c_p and loads are those of
// the material cut, edge_point<T>).
//
// Local chord line: the trailing edge is the cut point of largest x (the
// mean of the points there if the trailing edge is blunt), the leading edge
// the cut point farthest from it; chord = |LE − TE| in the x–z plane,
// twist = the nose-up angle of the chord line, x/c = (x − x_LE)·(TE − LE)/chord².
// Upper and lower side: by the sign of the face's area vector z component
// (it points into the body, so < 0 on the upper surface); a vertical face
// goes by its position against the chord line.
#pragma once

#include <cstddef>
#include <vector>

#include "mesh/connectivity.hpp"

namespace sdeu {

struct EdgePoint {
  int a = -1, b = -1;
  double t = 0.0; // x = (1 − t) x_a + t x_b
};

struct SectionSegment {
  std::size_t wall;  // index into the wall-face list the section was cut from
  EdgePoint p0, p1;
  double sign = 1.0; // N = sign·(Δz, 0, −Δx) points along the face's area vector (into the body)
  bool upper = true;
};

struct WingSection {
  double eta = 0.0, y = 0.0;
  double x_le = 0.0, z_le = 0.0, x_te = 0.0, z_te = 0.0, chord = 0.0, twist_deg = 0.0;
  std::vector<SectionSegment> segments;
};

struct SpanRange {
  double root = 0.0, tip = 0.0;
};

// Spanwise extent (y) of the nodes of the given wall faces.
SpanRange wall_span_range(const Connectivity &conn, const std::vector<double> &X,
                          const std::vector<std::size_t> &wall_faces);

// The section at η of the wall made of `wall_faces` (face ids, e.g. those of
// surface_pressure). Throws, naming η, when the plane cuts no face or the
// chord comes out zero.
WingSection cut_wing_section(const Connectivity &conn, const std::vector<double> &X,
                             const std::vector<std::size_t> &wall_faces, double eta);

template <class T> void edge_point(const T *X, const EdgePoint &e, T *p) {
  for (int d = 0; d < 3; ++d) p[d] = T(1.0 - e.t) * X[3 * e.a + d] + T(e.t) * X[3 * e.b + d];
}

// Chord fraction of a point (x, z) of the section's plane.
inline double chord_fraction(const WingSection &s, double x, double z) {
  const double cx = s.x_te - s.x_le, cz = s.z_te - s.z_le;
  return ((x - s.x_le) * cx + (z - s.z_le) * cz) / (s.chord * s.chord);
}

} // namespace sdeu
