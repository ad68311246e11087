// Section loads of a wing from the wall c_p along a spanwise cut
// (mesh/wing_section.hpp), per unit span and local chord c:
//   f = Σ_seg c_p,f N_seg,  N_seg = sign·(Δz, 0, −Δx) of the segment (the
//       area vector per unit span, into the body, as the face's S_f)
//   c_l = (f_z cos α − f_x sin α)/c,  c_d = (f_x cos α + f_z sin α)/c
//   c_m = −Σ c_p,f [(x_m − x_r) N_z − (z_m − z_r) N_x] / c²,  nose-up positive
// (the signs and axes of physics/loads.hpp), x_m the segment midpoint.
// Moment reference: the point at the fraction `moment_axis` (the -moment_axis
// value) of the local chord line, x_r = x_LE + f (x_TE − x_LE), likewise z_r:
// the local quarter chord for the default 0.25. On a constant-section
// (extruded) wing this is the 2D moment axis, so c_l, c_d, c_m are the 2D
// C_L, C_D, C_M there (a 2D chord of 1 from x = 0).
// The face c_p is the wall pressure of the loads (physics/surface.hpp); the
// gauge pressure is integrated, which on the closed cut of a closed wall is
// the absolute pressure's force (Σ N_seg = 0).
//
// Templated on the scalar: with the lfd tangents of c_p, of the node
// coordinates (the material cut moves with the body) and of the reference
// point (body-fixed) as AD directions, it gives the first harmonics
// c̃_l, c̃_d, c̃_m; the chord and α stay those of the mean section.
#pragma once

#include <cmath>
#include <vector>

#include "mesh/wing_section.hpp"

namespace sdeu {

template <class T> struct SectionLoads {
  T cl, cd, cm;
};

// The moment reference point of a section (x, y, z), on the mean grid.
inline std::array<double, 3> section_reference_point(const WingSection &s, double moment_axis) {
  return {s.x_le + moment_axis * (s.x_te - s.x_le), s.y, s.z_le + moment_axis * (s.z_te - s.z_le)};
}

// `cp` per wall face (the list the section was cut from), `ref` the (x, z)
// of the moment reference point.
template <class T>
SectionLoads<T> section_loads(const WingSection &s, const T *X, const std::vector<T> &cp, double alpha,
                              const T ref[2]) {
  T fx = T(0.0), fz = T(0.0), m = T(0.0);
  for (const SectionSegment &seg : s.segments) {
    T p0[3], p1[3];
    edge_point(X, seg.p0, p0);
    edge_point(X, seg.p1, p1);
    const T nx = T(seg.sign) * (p1[2] - p0[2]), nz = T(-seg.sign) * (p1[0] - p0[0]);
    const T xm = T(0.5) * (p0[0] + p1[0]), zm = T(0.5) * (p0[2] + p1[2]);
    const T &c = cp[seg.wall];
    fx += c * nx;
    fz += c * nz;
    m += c * ((xm - ref[0]) * nz - (zm - ref[1]) * nx);
  }
  const double ca = std::cos(alpha), sa = std::sin(alpha), ch = s.chord;
  SectionLoads<T> L;
  L.cl = (fz * T(ca) - fx * T(sa)) / T(ch);
  L.cd = (fx * T(ca) + fz * T(sa)) / T(ch);
  L.cm = -m / T(ch * ch);
  return L;
}

} // namespace sdeu
