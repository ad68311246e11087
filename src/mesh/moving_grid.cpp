#include "mesh/moving_grid.hpp"

#include "mesh/geometry.hpp"

namespace sdeu {

BdfCoefficients bdf_coefficients(bool bdf2, double dt) {
  return bdf2 ? BdfCoefficients{1.5 / dt, 2.0 / dt, 0.5 / dt} : BdfCoefficients{1.0 / dt, 1.0 / dt, 0.0};
}

std::vector<double> swept_volumes(const Connectivity &conn, const std::vector<double> &X0, const std::vector<double> &X1) {
  std::vector<double> dV(conn.faces.size());
  std::vector<double> Xm(X0.size());
  for (std::size_t i = 0; i < X0.size(); ++i) Xm[i] = 0.5 * (X0[i] + X1[i]);
  const int nn = conn.face_nodes();
  for (std::size_t fi = 0; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    const Point<double> S0 = face_area_vector(conn, f, X0.data()), S1 = face_area_vector(conn, f, X1.data());
    const Point<double> Sm = face_area_vector(conn, f, Xm.data());
    double v[3] = {0, 0, 0};
    for (int a = 0; a < nn; ++a)
      for (int d = 0; d < 3; ++d) v[d] += (X1[3 * f.node[a] + d] - X0[3 * f.node[a] + d]) / nn;
    // S(t) is linear in t in 2D (then Simpson = trapezoid, exact) and
    // quadratic in 3D: Simpson's rule integrates it exactly.
    double s = 0.0;
    for (int d = 0; d < 3; ++d) s += v[d] * (S0[d] + 4.0 * Sm[d] + S1[d]) / 6.0;
    dV[fi] = s;
  }
  return dV;
}

void bdf_grid_fluxes(bool bdf2, double dt, const std::vector<double> &dV, const std::vector<double> &dV_prev,
                     std::vector<double> *grid_flux) {
  grid_flux->resize(dV.size());
  for (std::size_t f = 0; f < dV.size(); ++f)
    (*grid_flux)[f] = bdf2 ? (3.0 * dV[f] - dV_prev[f]) / (2.0 * dt) : dV[f] / dt;
}

} // namespace sdeu
