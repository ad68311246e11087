// Derivatives of the MUSCL face state (physics/muscl.hpp) with respect to
// its three cells, by hand: the chain rule of the face Jacobian
// (flux_jacobian.hpp) multiplies them by ∂F/∂(q_left, q_right) of the Roe
// flux, so the AD runs through the Roe flux alone.
//
// f = q0 + ½ S(a, b),  a = qp − q0,  b = q0 − qm, so
//
//   ∂f/∂qp = ½ S_a,   ∂f/∂qm = −½ S_b,   ∂f/∂q0 = I + ½ (S_b − S_a).
//
// Density and energy (scalar van Albada, product form): with
// N = a b² + a² b + ε(a + b), Δ = a² + b² + 2ε,
//
//   S_a = (b² + 2ab + ε)/Δ − 2a N/Δ²,   S_b = (a² + 2ab + ε)/Δ − 2b N/Δ².
//
// Momentum (vector form S = w_a a + w_b b, w_a = (|b|² + ε)/Δ,
// w_b = (|a|² + ε)/Δ, Δ = |a|² + |b|² + 2ε): ∂w_a/∂a = −2 w_a a/Δ,
// ∂w_b/∂a = 2 w_a a/Δ, ∂w_a/∂b = 2 w_b b/Δ, ∂w_b/∂b = −2 w_b b/Δ, so the
// D×D blocks
//
//   S_a = w_a I + (2 w_a/Δ) (b − a) aᵀ,   S_b = w_b I + (2 w_b/Δ) (a − b) bᵀ.
//
// Frozen limiter: the weights are constants, S_a = w_a I, S_b = w_b I (the
// scalar ones with their own w_a = (b² + ε)/Δ, w_b = (a² + ε)/Δ).
// The tests hold these against AD of muscl_face_state itself.
#pragma once

#include <Eigen/Core>

#include "physics/muscl.hpp"

namespace sdeu {

template <int D> using VariableBlock = Eigen::Matrix<double, D + 2, D + 2, Eigen::RowMajor>;

// ∂f/∂qm, ∂f/∂q0, ∂f/∂qp of f = muscl_face_state(qm, q0, qp, opt, eps).
template <int D> struct MusclJacobian {
  VariableBlock<D> dm, d0, dp;
};

template <int D>
MusclJacobian<D> muscl_face_state_jacobian(const State<double, D> &qm, const State<double, D> &q0,
                                           const State<double, D> &qp, const MusclOptions &opt,
                                           const State<double, D> &eps) {
  MusclJacobian<D> J;
  J.dm.setZero();
  J.dp.setZero();
  J.d0.setIdentity();
  if (opt.order == Reconstruction::FirstOrder) return J;
  // S_a, S_b of every variable, block diagonal (scalar ρ, ρE; D×D momentum)
  VariableBlock<D> Sa = VariableBlock<D>::Zero(), Sb = VariableBlock<D>::Zero();
  for (int m : {int(kDensity), energy_index<D>()}) {
    const double a = qp[m] - q0[m], b = q0[m] - qm[m], e = eps[m], den = a * a + b * b + 2.0 * e;
    if (opt.frozen_limiter) {
      Sa(m, m) = (b * b + e) / den;
      Sb(m, m) = (a * a + e) / den;
    } else {
      const double N = a * b * b + a * a * b + e * (a + b);
      Sa(m, m) = (b * b + 2.0 * a * b + e) / den - 2.0 * a * N / (den * den);
      Sb(m, m) = (a * a + 2.0 * a * b + e) / den - 2.0 * b * N / (den * den);
    }
  }
  double a[D], b[D], aa = 0.0, bb = 0.0;
  for (int d = 0; d < D; ++d) {
    a[d] = qp[kMomentum + d] - q0[kMomentum + d], b[d] = q0[kMomentum + d] - qm[kMomentum + d];
    aa += a[d] * a[d], bb += b[d] * b[d];
  }
  const double e = eps[kMomentum], den = aa + bb + 2.0 * e, wa = (bb + e) / den, wb = (aa + e) / den;
  for (int d = 0; d < D; ++d) {
    Sa(kMomentum + d, kMomentum + d) = wa;
    Sb(kMomentum + d, kMomentum + d) = wb;
    if (opt.frozen_limiter) continue;
    for (int k = 0; k < D; ++k) {
      Sa(kMomentum + d, kMomentum + k) += 2.0 * wa / den * (b[d] - a[d]) * a[k];
      Sb(kMomentum + d, kMomentum + k) += 2.0 * wb / den * (a[d] - b[d]) * b[k];
    }
  }
  J.dp = 0.5 * Sa;
  J.dm = -0.5 * Sb;
  J.d0 += 0.5 * (Sb - Sa);
  return J;
}

// f = muscl_face_state_one_sided(q0, qp) = ½(q0 + qp) (MUSCL), q0 (first order).
template <int D> MusclJacobian<D> muscl_face_state_one_sided_jacobian(const MusclOptions &opt) {
  MusclJacobian<D> J;
  J.dm.setZero();
  const bool first = opt.order == Reconstruction::FirstOrder;
  J.d0 = (first ? 1.0 : 0.5) * VariableBlock<D>::Identity();
  J.dp = (first ? 0.0 : 0.5) * VariableBlock<D>::Identity();
  return J;
}

} // namespace sdeu
