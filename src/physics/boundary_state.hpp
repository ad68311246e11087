// Boundary conditions as outer ("ghost") face states. The boundary face flux
// is the same Roe flux as everywhere else, between the interior face state
// q_in and the outer state q_b made here, so the boundary Jacobian comes from
// differentiating this code too.
//
// Slip wall on a moving grid: q_b mirrors q_in in the wall frame (relative
// normal velocity reversed, u_b = u_in − 2(u_in·n − v_n) n). The Roe average
// of a mirror pair has zero relative normal velocity, so the Roe flux carries
// no mass and no energy through the wall, and a wall pressure p_in + ρc(U_in)
// from the acoustic wave: the characteristic slip condition.
//
// Far field by characteristics (Riemann invariants of the face-normal 1D
// problem, Whitfield & Janus 1984; Blazek, ch. 8): supersonic inflow takes the
// free stream, supersonic outflow the interior; subsonic faces take
// R+ = U + 2c/(γ−1) from the side it comes from, R− likewise, and entropy
// and tangential velocity from upstream. All velocities relative to the face.
#pragma once

#include "physics/gas.hpp"

namespace sdeu {

template <int D, class T>
State<T, D> slip_wall_state(const State<T, D> &q_in, const Vector<T, D> &n, const T &v_n, const Gas &gas) {
  Primitive<T, D> w = to_primitive<D>(q_in, gas);
  const T U = dot<D>(w.u, n) - v_n;
  for (int d = 0; d < D; ++d) w.u[d] -= T(2.0) * U * n[d];
  return to_conserved<D>(w, gas);
}

template <int D, class T>
State<T, D> far_field_state(const State<T, D> &q_in, const State<T, D> &q_inf, const Vector<T, D> &n, const T &v_n,
                            const Gas &gas) {
  using std::pow;
  using std::sqrt;
  const double g = gas.gamma;
  const Primitive<T, D> wi = to_primitive<D>(q_in, gas);
  Primitive<T, D> wf;
  wf = to_primitive<D>(q_inf, gas);
  const T ci = sound_speed<D>(wi, gas), cf = sound_speed<D>(wf, gas);
  const T Ui = dot<D>(wi.u, n) - v_n, Uf = dot<D>(wf.u, n) - v_n;

  if (value(Ui) <= -value(ci)) return to_conserved<D>(wf, gas); // supersonic inflow
  if (value(Ui) >= value(ci)) return q_in;                       // supersonic outflow

  const T r_plus = Ui + T(2.0 / (g - 1.0)) * ci;
  const T r_minus = Uf - T(2.0 / (g - 1.0)) * cf;
  const T Ub = T(0.5) * (r_plus + r_minus);
  const T cb = T(0.25 * (g - 1.0)) * (r_plus - r_minus);
  // Entropy and tangential velocity come from upstream: the free stream where
  // Ub < 0 (inflow), the interior where Ub > 0. The switch is smoothed over
  // |Ub| < 0.02 c (a C¹ cubic step), so that R stays differentiable on the
  // far-field faces the flow crosses tangentially.
  const T s = Ub / (T(0.02) * cb);
  T w_in; // weight of the interior state
  if (value(s) <= -1.0) w_in = T(0.0);
  else if (value(s) >= 1.0) w_in = T(1.0);
  else w_in = T(0.5) + T(0.75) * s - T(0.25) * s * s * s;
  const T entropy = w_in * wi.p / pow(wi.rho, g) + (T(1.0) - w_in) * wf.p / pow(wf.rho, g);
  Primitive<T, D> wb;
  wb.rho = pow(T(cb * cb / (T(g) * entropy)), 1.0 / (g - 1.0));
  wb.p = wb.rho * cb * cb / T(g);
  for (int d = 0; d < D; ++d) {
    const T ut_in = wi.u[d] - Ui * n[d], ut_inf = wf.u[d] - Uf * n[d]; // tangential parts (and v_n n)
    wb.u[d] = w_in * ut_in + (T(1.0) - w_in) * ut_inf + Ub * n[d];
  }
  return to_conserved<D>(wb, gas);
}

} // namespace sdeu
