// Far-field point-vortex correction in 2D (Usab & Murman 1983; Thomas &
// Salas 1986). A lifting airfoil's flow decays to the free stream only like
// Γ/r: with the far field at 20 chords, imposing the bare free stream there
// fixes the wrong circulation and lowers the lift by several per cent. The
// far-field state is instead the free stream plus the compressible point
// vortex of the airfoil's own circulation Γ = L/(ρ∞U∞) = ½ C_L c U∞
// (Kutta–Joukowski), centred at the quarter chord:
//
//   u = U∞ cos α + Γβ sin θ / (2πr (1 − M² sin²(θ − α)))
//   v = U∞ sin α − Γβ cos θ / (2πr (1 − M² sin²(θ − α))),   β = √(1 − M²),
//
// (r, θ) the polar coordinates of the face centre about the vortex, with the
// total enthalpy and the entropy of the free stream (ρ, p follow). The
// velocity per unit Γ at each far-field face is computed once on the
// reference grid and frozen under grid motion, like the limiter's ε
// (muscl.hpp), so the boundary condition is a function of Γ alone.
//
// Γ itself comes from the wall fluxes of the current state (circulation() in
// residual.hpp), which couples every far-field cell to every wall cell: the
// exact Jacobian gains the rank-one term (∂R/∂Γ)(∂Γ/∂q)ᵀ
// (jacobian/vortex_coupling.hpp).
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "physics/gas.hpp"

namespace sdeu {

struct FarFieldVortex {
  bool on = false;
  std::array<double, 2> centre{0.25, 0.0};
  std::vector<std::array<double, 2>> influence; // velocity per unit Γ at each face (zero off the far field)
  // on one rank's part of a distributed problem: Γ's wall sum over all ranks
  // (each rank has its own wall faces); empty on one rank
  std::function<double(double)> sum_over_ranks;
};

// The velocity per unit circulation of the compressible point vortex at p.
inline std::array<double, 2> vortex_influence(const std::array<double, 2> &centre, const double *p, double mach,
                                              double alpha) {
  const double dx = p[0] - centre[0], dy = p[1] - centre[1];
  const double r = std::hypot(dx, dy), theta = std::atan2(dy, dx);
  const double beta = std::sqrt(1.0 - mach * mach);
  const double s = std::sin(theta - alpha);
  const double k = beta / (2.0 * M_PI * r * (1.0 - mach * mach * s * s));
  return {k * std::sin(theta), -k * std::cos(theta)};
}

// The free stream plus the vortex Γ·e (e the face's influence), at the free
// stream's total enthalpy and entropy.
template <class T>
State<T, 2> vortex_free_stream(const State<double, 2> &q_inf, const std::array<double, 2> &e, const T &gamma,
                               const Gas &gas) {
  using std::pow;
  const double g = gas.gamma;
  const Primitive<double, 2> w = to_primitive<2>(q_inf, gas);
  const double a2_inf = g * w.p / w.rho;
  const double h_total = a2_inf / (g - 1.0) + 0.5 * (w.u[0] * w.u[0] + w.u[1] * w.u[1]);
  const double entropy = w.p / std::pow(w.rho, g);
  Primitive<T, 2> v;
  v.u[0] = T(w.u[0]) + gamma * e[0];
  v.u[1] = T(w.u[1]) + gamma * e[1];
  const T a2 = T(g - 1.0) * (T(h_total) - T(0.5) * (v.u[0] * v.u[0] + v.u[1] * v.u[1]));
  v.rho = pow(T(a2 / (g * entropy)), 1.0 / (g - 1.0));
  v.p = v.rho * a2 / T(g);
  return to_conserved<2>(v, gas);
}

} // namespace sdeu
