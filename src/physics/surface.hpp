// Surface pressure on the wall faces, from the same wall-face flux that
// gives the loads (loads.hpp): p_w = F_mom·S/|S|², c_p = (p_w − p∞)/q∞.
#pragma once

#include <vector>

#include "physics/loads.hpp"

namespace sdeu {

template <class T> struct SurfacePoint {
  std::size_t face;
  double x, y, z; // face centre on the mean grid
  T cp;
};

template <int D, class T>
std::vector<SurfacePoint<T>> surface_pressure(const Connectivity &conn, const Scheme<D> &s, const Geometry<T> &g,
                                              const double *Xmean, const T *q, double q_inf, bool subtract_p_inf = true) {
  std::vector<SurfacePoint<T>> out;
  const double p_inf = pressure<D>(s.q_inf, s.gas);
  const int nn = conn.face_nodes();
  for (std::size_t fi = conn.interior_faces; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    if (f.boundary != int(BoundaryKind::Wall)) continue;
    const Vector<T, D> F = wall_force<D, T>(s, f, g, fi, q);
    T fs = T(0.0), s2 = T(0.0);
    for (int d = 0; d < D; ++d) fs += F[d] * g.area[fi][d], s2 += g.area[fi][d] * g.area[fi][d];
    if (value(s2) == 0.0) continue;
    SurfacePoint<T> pt;
    pt.face = fi;
    pt.x = pt.y = pt.z = 0.0;
    for (int a = 0; a < nn; ++a) {
      pt.x += Xmean[3 * f.node[a]] / nn;
      pt.y += Xmean[3 * f.node[a] + 1] / nn;
      pt.z += Xmean[3 * f.node[a] + 2] / nn;
    }
    pt.cp = (fs / s2 - T(subtract_p_inf ? p_inf : 0.0)) / T(q_inf);
    out.push_back(pt);
  }
  return out;
}

} // namespace sdeu
