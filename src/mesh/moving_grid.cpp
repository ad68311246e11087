#include "mesh/moving_grid.hpp"

#include "mesh/geometry.hpp"

namespace sdeu {

BdfCoefficients bdf_coefficients(bool bdf2, double dt) {
  return bdf2 ? BdfCoefficients{1.5 / dt, 2.0 / dt, 0.5 / dt} : BdfCoefficients{1.0 / dt, 1.0 / dt, 0.0};
}

std::vector<double> swept_volumes(const Connectivity &conn, const std::vector<double> &X0, const std::vector<double> &X1) {
  // δV_f = ∫₀¹ g_f(X(t), Ẋ) dt with X(t) = X0 + t Ẋ, Ẋ = X1 − X0: g_f (geometry.hpp)
  // is the exact rate of the volume swept by the bilinear face, and a
  // polynomial of degree 2 in t (degree 1 in 2D), so Simpson's rule gives the
  // exact volume swept by the face; Σ_f δV_f = V(X1) − V(X0) for every cell.
  std::vector<double> dV(conn.faces.size());
  std::vector<double> Xm(X0.size()), Xdot(X0.size());
  for (std::size_t i = 0; i < X0.size(); ++i) Xm[i] = 0.5 * (X0[i] + X1[i]), Xdot[i] = X1[i] - X0[i];
  for (std::size_t fi = 0; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    auto rate = [&](const std::vector<double> &X) {
      return face_grid_flux(conn, f, face_area_vector(conn, f, X.data()), X.data(), Xdot.data());
    };
    dV[fi] = (rate(X0) + 4.0 * rate(Xm) + rate(X1)) / 6.0;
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
