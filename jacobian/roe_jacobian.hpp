// ∂F/∂(q_L, q_R) of the Roe flux with the Harten–Yee correction
// (physics/roe_flux.hpp), differentiated by hand: the interior-face blocks
// of the chain rule (flux_jacobian.hpp) without an AD pass.
//
// F = ½[f(q_L) + f(q_R) − d], d = |A|Δq of the Roe-averaged state. The
// physical-flux Jacobians ∂f/∂q are the closed forms (q = (ρ, m, E),
// u = m/ρ, U = u·n − v_n, H = (E + p)/ρ):
//
//   ∂f_ρ = (−v_n, nᵀ, 0),
//   ∂f_m = U e_m + u (−u·n, nᵀ, 0) + n ∂p,
//   ∂f_E = U e_E + H (−u·n, nᵀ, 0) + (u·n) ∂p,   ∂p = (γ−1)(½|u|², −uᵀ, 1).
//
// The dissipation is differentiated statement by statement in the order of
// roe_flux: every intermediate (Roe weights, averages, c, jumps, wave
// strengths, smoothed eigenvalues Ψ(λ, δ)) carries its gradient with respect
// to (q_L, q_R), 2·NV numbers, formed in one expression from the gradients
// it depends on. Compared with the AD pass (an AD number per operation,
// constants included) this skips the derivatives of f (closed form above)
// and the temporaries: tests/test_jacobian.cpp holds it against AD of
// roe_flux to round-off, value and blocks, on random states across the
// entropy-fix branches, and the assembled blocks against the full AD of the
// face kernel.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "jacobian/muscl_jacobian.hpp"
#include "physics/roe_flux.hpp"

namespace sdeu {

template <int D> struct RoeJacobian {
  State<double, D> F;       // roe_flux per unit area
  VariableBlock<D> dL, dR;  // ∂F/∂q_L, ∂F/∂q_R per unit area
};

namespace roe_jacobian_detail {

// Ψ(z, δ) of harten_yee_abs and its gradient from those of z and δ.
template <class G> double harten_yee_abs_grad(double z, const G &gz, double delta, const G &gdelta, G &out) {
  const double a = std::abs(z);
  if (a >= delta) {
    out = z < 0.0 ? G(-gz) : gz;
    return a;
  }
  const double v = (z * z + delta * delta) / (2.0 * delta);
  out = (z / delta) * gz + (1.0 - v / delta) * gdelta;
  return v;
}

// ∂f/∂q of the physical flux (closed form, see above), NV×NV.
template <int D>
void physical_flux_jacobian(const State<double, D> &q, const Primitive<double, D> &w, const Vector<double, D> &n,
                            double v_n, double gm1, VariableBlock<D> &A) {
  constexpr int NV = D + 2, E = D + 1;
  double un = w.u[0] * n[0], u2 = w.u[0] * w.u[0];
  for (int d = 1; d < D; ++d) un += w.u[d] * n[d], u2 += w.u[d] * w.u[d];
  const double U = un - v_n, H = (q[E] + w.p) / w.rho;
  double dp[NV], dun[NV]; // ∂p/∂q and ρ ∂(u·n)/∂q
  dp[0] = 0.5 * gm1 * u2, dun[0] = -un;
  for (int d = 0; d < D; ++d) dp[1 + d] = -gm1 * w.u[d], dun[1 + d] = n[d];
  dp[E] = gm1, dun[E] = 0.0;
  for (int k = 0; k < NV; ++k) {
    A(0, k) = k == 0 ? -v_n : dun[k];
    for (int d = 0; d < D; ++d) A(1 + d, k) = w.u[d] * dun[k] + n[d] * dp[k];
    A(E, k) = H * dun[k] + un * dp[k];
  }
  for (int d = 0; d < D; ++d) A(1 + d, 1 + d) += U;
  A(E, E) += U;
}

} // namespace roe_jacobian_detail

// roe_flux(qL, qR, n, v_n) per unit area and its blocks.
template <int D>
RoeJacobian<D> roe_flux_jacobian(const State<double, D> &qL, const State<double, D> &qR, const Vector<double, D> &n,
                                 double v_n, const Gas &gas, const RoeOptions &opt) {
  constexpr int NV = D + 2, E = D + 1, N2 = 2 * NV;
  using G = Eigen::Array<double, N2, 1>; // gradient over (q_L, q_R)
  using roe_jacobian_detail::harten_yee_abs_grad;
  using std::sqrt;
  const double gm1 = gas.gamma - 1.0;
  const Primitive<double, D> wL = to_primitive<D>(qL, gas), wR = to_primitive<D>(qR, gas);
  const State<double, D> fL = physical_flux<D>(qL, wL, n, v_n), fR = physical_flux<D>(qR, wR, n, v_n);

  // gradients of the side primitives: u_d, p, H of side s in slots s·NV ..
  G guL[D], guR[D], gpL = G::Zero(), gpR = G::Zero(), gHL, gHR;
  auto side = [&](const State<double, D> &q, const Primitive<double, D> &w, int o, G *gu, G &gp, G &gH) {
    double u2 = 0.0;
    for (int d = 0; d < D; ++d) u2 += w.u[d] * w.u[d];
    for (int d = 0; d < D; ++d) {
      gu[d] = G::Zero();
      gu[d][o] = -w.u[d] / w.rho;
      gu[d][o + 1 + d] = 1.0 / w.rho;
    }
    gp[o] = 0.5 * gm1 * u2;
    for (int d = 0; d < D; ++d) gp[o + 1 + d] = -gm1 * w.u[d];
    gp[o + E] = gm1;
    const double H = (q[E] + w.p) / w.rho; // ∂H = (e_E + ∂p − H e_ρ)/ρ
    gH = gp / w.rho;
    gH[o] -= H / w.rho;
    gH[o + E] += 1.0 / w.rho;
  };
  side(qL, wL, 0, guL, gpL, gHL);
  side(qR, wR, NV, guR, gpR, gHR);

  // Roe averages
  const double sL = sqrt(wL.rho), sR = sqrt(wR.rho), sS = sL + sR;
  const double wgtL = sL / sS, wgtR = sR / sS;
  G gsL = G::Zero(), gsR = G::Zero();
  gsL[0] = 0.5 / sL, gsR[NV] = 0.5 / sR;
  const G gwL = (sR * gsL - sL * gsR) / (sS * sS); // ∂wgtR = −∂wgtL
  const double HL = (qL[E] + wL.p) / wL.rho, HR = (qR[E] + wR.p) / wR.rho;
  Vector<double, D> u;
  G gu[D];
  double u2 = 0.0;
  G gu2 = G::Zero();
  for (int d = 0; d < D; ++d) {
    u[d] = wgtL * wL.u[d] + wgtR * wR.u[d];
    gu[d] = (wL.u[d] - wR.u[d]) * gwL + wgtL * guL[d] + wgtR * guR[d];
    u2 += u[d] * u[d];
    gu2 += (2.0 * u[d]) * gu[d];
  }
  const double rho = sL * sR;
  const G grho = sR * gsL + sL * gsR;
  const double H = wgtL * HL + wgtR * HR;
  const G gH = (HL - HR) * gwL + wgtL * gHL + wgtR * gHR;
  const double c2 = gm1 * (H - 0.5 * u2);
  const G gc2 = gm1 * (gH - 0.5 * gu2);
  const double c = sqrt(c2);
  const G gc = gc2 / (2.0 * c);
  const double un = dot<D>(u, n);
  G gun = n[0] * gu[0];
  for (int d = 1; d < D; ++d) gun += n[d] * gu[d];
  const double U = un - v_n;

  // jumps and wave strengths
  const double dp = wR.p - wL.p, drho = wR.rho - wL.rho;
  const G gdp = gpR - gpL;
  G gdrho = G::Zero();
  gdrho[0] = -1.0, gdrho[NV] = 1.0;
  Vector<double, D> du;
  G gdu[D];
  for (int d = 0; d < D; ++d) du[d] = wR.u[d] - wL.u[d], gdu[d] = guR[d] - guL[d];
  const double dun = dot<D>(du, n);
  G gdun = n[0] * gdu[0];
  for (int d = 1; d < D; ++d) gdun += n[d] * gdu[d];
  const double rc = rho * c;
  const G grc = c * grho + rho * gc;
  const double a_minus = (dp - rc * dun) / (2.0 * c2);
  const double a_plus = (dp + rc * dun) / (2.0 * c2);
  const G gam = (gdp - dun * grc - rc * gdun) / (2.0 * c2) - (a_minus / c2) * gc2;
  const G gap = (gdp + dun * grc + rc * gdun) / (2.0 * c2) - (a_plus / c2) * gc2;
  const double a_entropy = drho - dp / c2;
  const G gae = gdrho - gdp / c2 + (dp / (c2 * c2)) * gc2;

  // δ and the smoothed eigenvalues
  const double root = sqrt(U * U + 1e-4 * c2);
  const double delta = opt.entropy_fix * (root + c);
  const G gdelta = opt.entropy_fix * ((U * gun + 0.5e-4 * gc2) / root + gc);
  G glm, gl0, glp;
  const double l_minus = harten_yee_abs_grad(U - c, G(gun - gc), delta, gdelta, glm);
  const double l_zero = harten_yee_abs_grad(U, gun, delta, gdelta, gl0);
  const double l_plus = harten_yee_abs_grad(U + c, G(gun + gc), delta, gdelta, glp);

  // d = Σ |λ_k| α_k r_k and its gradient
  const double am = l_minus * a_minus, ap = l_plus * a_plus, ae = l_zero * a_entropy;
  const G gamw = a_minus * glm + l_minus * gam, gapw = a_plus * glp + l_plus * gap, gaew = a_entropy * gl0 + l_zero * gae;
  double udu = u[0] * du[0];
  G gudu = du[0] * gu[0] + u[0] * gdu[0];
  for (int d = 1; d < D; ++d) udu += u[d] * du[d], gudu += du[d] * gu[d] + u[d] * gdu[d];
  const double lr = l_zero * rho;
  const G glr = rho * gl0 + l_zero * grho;
  State<double, D> diss;
  G gdiss[NV];
  diss[kDensity] = am + ae + ap;
  gdiss[kDensity] = gamw + gaew + gapw;
  for (int d = 0; d < D; ++d) {
    const double shear = du[d] - dun * n[d];
    diss[kMomentum + d] = am * (u[d] - c * n[d]) + ae * u[d] + ap * (u[d] + c * n[d]) + lr * shear;
    gdiss[kMomentum + d] = (u[d] - c * n[d]) * gamw + am * (gu[d] - n[d] * gc) + u[d] * gaew + ae * gu[d] +
                           (u[d] + c * n[d]) * gapw + ap * (gu[d] + n[d] * gc) + shear * glr +
                           lr * (gdu[d] - n[d] * gdun);
  }
  const double shear_e = udu - un * dun;
  diss[E] = am * (H - un * c) + ae * 0.5 * u2 + ap * (H + un * c) + lr * shear_e;
  gdiss[E] = (H - un * c) * gamw + am * (gH - c * gun - un * gc) + (0.5 * u2) * gaew + ae * 0.5 * gu2 +
             (H + un * c) * gapw + ap * (gH + c * gun + un * gc) + shear_e * glr +
             lr * (gudu - dun * gun - un * gdun);

  RoeJacobian<D> J;
  for (int m = 0; m < NV; ++m) J.F[m] = 0.5 * (fL[m] + fR[m] - diss[m]);
  roe_jacobian_detail::physical_flux_jacobian<D>(qL, wL, n, v_n, gm1, J.dL);
  roe_jacobian_detail::physical_flux_jacobian<D>(qR, wR, n, v_n, gm1, J.dR);
  for (int m = 0; m < NV; ++m)
    for (int k = 0; k < NV; ++k) {
      J.dL(m, k) = 0.5 * (J.dL(m, k) - gdiss[m][k]);
      J.dR(m, k) = 0.5 * (J.dR(m, k) - gdiss[m][NV + k]);
    }
  return J;
}

} // namespace sdeu
