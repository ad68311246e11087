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

// ∂f/∂q_c of f = muscl_face_state(qm, q0, qp, opt, eps) for the cells
// c = 0, 1, 2 (qm, q0, qp), in its block-diagonal form: a number for ρ and
// for ρE, a D×D block for the momentum.
template <int D> struct MusclJacobian {
  enum Cell { kBehind = 0, kSelf = 1, kAcross = 2 };
  double rho[3], energy[3];
  Eigen::Matrix<double, D, D> mom[3];

  VariableBlock<D> block(int c) const {
    VariableBlock<D> B = VariableBlock<D>::Zero();
    B(kDensity, kDensity) = rho[c];
    B(energy_index<D>(), energy_index<D>()) = energy[c];
    B.template block<D, D>(kMomentum, kMomentum) = mom[c];
    return B;
  }
  // out (+)= A ∂f/∂q_c for an NV×NV block A, with the zeros left out
  void right_multiply(const VariableBlock<D> &A, int c, VariableBlock<D> &out, bool add) const {
    constexpr int E = energy_index<D>();
    if (add) {
      out.col(kDensity) += rho[c] * A.col(kDensity);
      out.col(E) += energy[c] * A.col(E);
      out.template middleCols<D>(kMomentum) += A.template middleCols<D>(kMomentum) * mom[c];
    } else {
      out.col(kDensity) = rho[c] * A.col(kDensity);
      out.col(E) = energy[c] * A.col(E);
      out.template middleCols<D>(kMomentum).noalias() = A.template middleCols<D>(kMomentum) * mom[c];
    }
  }
};

// f = q0 + ½ S(a, b): ∂f/∂qm = −½ S_b, ∂f/∂q0 = I + ½(S_b − S_a), ∂f/∂qp = ½ S_a.
template <int D>
MusclJacobian<D> muscl_face_state_jacobian(const State<double, D> &qm, const State<double, D> &q0,
                                           const State<double, D> &qp, const MusclOptions &opt,
                                           const State<double, D> &eps) {
  using J_t = MusclJacobian<D>;
  J_t J;
  auto set_scalar = [&](double *out, double Sa, double Sb) {
    out[J_t::kBehind] = -0.5 * Sb, out[J_t::kSelf] = 1.0 + 0.5 * (Sb - Sa), out[J_t::kAcross] = 0.5 * Sa;
  };
  if (opt.order == Reconstruction::FirstOrder) {
    set_scalar(J.rho, 0.0, 0.0), set_scalar(J.energy, 0.0, 0.0);
    for (int c = 0; c < 3; ++c) J.mom[c].setZero();
    J.mom[J_t::kSelf].setIdentity();
    return J;
  }
  for (int m : {int(kDensity), energy_index<D>()}) {
    const double a = qp[m] - q0[m], b = q0[m] - qm[m], e = eps[m], den = a * a + b * b + 2.0 * e;
    double Sa, Sb;
    if (opt.frozen_limiter) {
      Sa = (b * b + e) / den;
      Sb = (a * a + e) / den;
    } else {
      const double N = a * b * b + a * a * b + e * (a + b);
      Sa = (b * b + 2.0 * a * b + e) / den - 2.0 * a * N / (den * den);
      Sb = (a * a + 2.0 * a * b + e) / den - 2.0 * b * N / (den * den);
    }
    set_scalar(m == kDensity ? J.rho : J.energy, Sa, Sb);
  }
  Eigen::Matrix<double, D, 1> a, b;
  for (int d = 0; d < D; ++d) a[d] = qp[kMomentum + d] - q0[kMomentum + d], b[d] = q0[kMomentum + d] - qm[kMomentum + d];
  const double e = eps[kMomentum], aa = a.squaredNorm(), bb = b.squaredNorm(), den = aa + bb + 2.0 * e;
  const double wa = (bb + e) / den, wb = (aa + e) / den;
  using Mat = Eigen::Matrix<double, D, D>;
  Mat Sa = wa * Mat::Identity(), Sb = wb * Mat::Identity();
  if (!opt.frozen_limiter) {
    Sa.noalias() += (2.0 * wa / den) * (b - a) * a.transpose();
    Sb.noalias() += (2.0 * wb / den) * (a - b) * b.transpose();
  }
  J.mom[J_t::kBehind] = -0.5 * Sb;
  J.mom[J_t::kSelf] = Mat::Identity() + 0.5 * (Sb - Sa);
  J.mom[J_t::kAcross] = 0.5 * Sa;
  return J;
}

// f = muscl_face_state_one_sided(q0, qp) = ½(q0 + qp) (MUSCL), q0 (first order).
template <int D> MusclJacobian<D> muscl_face_state_one_sided_jacobian(const MusclOptions &opt) {
  using J_t = MusclJacobian<D>;
  const bool first = opt.order == Reconstruction::FirstOrder;
  const double self = first ? 1.0 : 0.5, across = first ? 0.0 : 0.5;
  J_t J;
  J.rho[J_t::kBehind] = J.energy[J_t::kBehind] = 0.0;
  J.rho[J_t::kSelf] = J.energy[J_t::kSelf] = self;
  J.rho[J_t::kAcross] = J.energy[J_t::kAcross] = across;
  J.mom[J_t::kBehind].setZero();
  J.mom[J_t::kSelf] = self * Eigen::Matrix<double, D, D>::Identity();
  J.mom[J_t::kAcross] = across * Eigen::Matrix<double, D, D>::Identity();
  return J;
}

} // namespace sdeu
