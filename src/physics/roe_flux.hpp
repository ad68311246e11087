// Roe flux-difference splitting (Roe 1981) on a moving face, with the
// Harten–Yee entropy correction of Eqs. 15–16 (Kreiselmaier & Laschka 2000).
//
//   F = ½[F(qL) + F(qR)] − ½ R|Λ|L (qR − qL)              (Eq. 14, nonlinear form)
//
// The face has area vector S = A n̂ and moves with normal speed v_n (grid
// velocity · n̂), so every flux uses the relative normal velocity U = u·n̂ − v_n
// (the paper's contravariant U with ξ_t, Eq. 2) and the energy flux is
// eU + p u·n̂ = U(e + p) − ξ_t p. The eigenvalues U, U ± c of the Roe-averaged
// state are replaced by Ψ*(λ) of Eq. 15, with δ = δ1 (|U| + c) (Eq. 16 in
// unit-normal form), a C¹ function so that Newton and the linearised
// system (Eq. 22) see a differentiable flux.
//
// Constants multiply as plain doubles (0.5 * x, not T(0.5) * x): the same
// numbers for every T, and for AD no product with a zero derivative vector.
//
// A pure function of its arguments, templated on the scalar: the residual
// (double), Jacobian blocks and grid sensitivities (AD) and complex-step
// checks all run this one code.
#pragma once

#include "physics/gas.hpp"

namespace sdeu {

struct RoeOptions {
  double entropy_fix = 0.05; // δ1 of Eq. 16
};

// Physical flux through a moving face of unit normal n, relative normal
// velocity U = u·n − v_n.
// The face geometry (n, v_n) may be of a plainer scalar Tn than the states:
// the Jacobian blocks differentiate with respect to the states only.
template <int D, class T, class Tn = T>
State<T, D> physical_flux(const State<T, D> &q, const Primitive<T, D> &w, const Vector<Tn, D> &n, const Tn &v_n) {
  const T un = dot<D>(w.u, n);
  const T U = un - v_n;
  State<T, D> f;
  f[kDensity] = q[kDensity] * U;
  for (int d = 0; d < D; ++d) f[kMomentum + d] = q[kMomentum + d] * U + w.p * n[d];
  f[energy_index<D>()] = q[energy_index<D>()] * U + w.p * un;
  return f;
}

// Eq. 15: |z| smoothed below δ.
template <class T> T harten_yee_abs(const T &z, const T &delta) {
  const T a = abs_value(z);
  if (value(a) >= value(delta)) return a;
  return (z * z + delta * delta) / (2.0 * delta);
}

// Numerical flux per unit area: multiply by |S| for the face flux.
template <int D, class T, class Tn = T>
State<T, D> roe_flux(const State<T, D> &qL, const State<T, D> &qR, const Vector<Tn, D> &n, const Tn &v_n,
                     const Gas &gas, const RoeOptions &opt) {
  using std::sqrt;
  const Primitive<T, D> wL = to_primitive<D>(qL, gas), wR = to_primitive<D>(qR, gas);
  const State<T, D> fL = physical_flux<D>(qL, wL, n, v_n), fR = physical_flux<D>(qR, wR, n, v_n);

  // Roe averages.
  const T sL = sqrt(wL.rho), sR = sqrt(wR.rho);
  const T wgtL = sL / (sL + sR), wgtR = sR / (sL + sR);
  const T HL = (qL[energy_index<D>()] + wL.p) / wL.rho, HR = (qR[energy_index<D>()] + wR.p) / wR.rho;
  Vector<T, D> u;
  T u2 = T(0.0);
  for (int d = 0; d < D; ++d) {
    u[d] = wgtL * wL.u[d] + wgtR * wR.u[d];
    u2 += u[d] * u[d];
  }
  const T rho = sL * sR;
  const T H = wgtL * HL + wgtR * HR;
  const T c2 = (gas.gamma - 1.0) * (H - 0.5 * u2);
  const T c = sqrt(c2);
  const T un = dot<D>(u, n);
  const T U = un - v_n;

  // Jumps and wave strengths.
  const T dp = wR.p - wL.p, drho = wR.rho - wL.rho;
  Vector<T, D> du;
  for (int d = 0; d < D; ++d) du[d] = wR.u[d] - wL.u[d];
  const T dun = dot<D>(du, n);
  const T a_minus = (dp - rho * c * dun) / (2.0 * c2);
  const T a_plus = (dp + rho * c * dun) / (2.0 * c2);
  const T a_entropy = drho - dp / c2;

  // Eq. 16 with |U| smoothed over 1 % of c: a kink of δ at U = 0 (stagnation
  // points, the wake, tangential far-field faces) would make R only piecewise
  // differentiable, and finite differences of it noisy.
  const T delta = opt.entropy_fix * (sqrt(U * U + 1e-4 * c2) + c);
  const T l_minus = harten_yee_abs(T(U - c), delta);
  const T l_zero = harten_yee_abs(U, delta);
  const T l_plus = harten_yee_abs(T(U + c), delta);

  // |A|Δq = Σ |λ_k| α_k r_k
  State<T, D> diss;
  const T am = l_minus * a_minus, ap = l_plus * a_plus, ae = l_zero * a_entropy;
  const T udu = dot<D>(u, du);
  diss[kDensity] = am + ae + ap;
  for (int d = 0; d < D; ++d)
    diss[kMomentum + d] = am * (u[d] - c * n[d]) + ae * u[d] + ap * (u[d] + c * n[d]) +
                          l_zero * rho * (du[d] - dun * n[d]);
  diss[energy_index<D>()] = am * (H - un * c) + ae * 0.5 * u2 + ap * (H + un * c) +
                            l_zero * rho * (udu - un * dun);

  State<T, D> f;
  for (int m = 0; m < D + 2; ++m) f[m] = 0.5 * (fL[m] + fR[m] - diss[m]);
  return f;
}

} // namespace sdeu
