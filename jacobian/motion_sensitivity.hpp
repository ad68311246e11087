// Sensitivities of the residual, the cell volumes and the loads to grid
// motion, by forward AD (one derivative) through the same residual code:
// the perturbation metrics of Eq. 8 and the inhomogeneous terms of Eq. 13
// (the motion source S̃⁽²⁾) without a line of hand-linearised metrics.
//
// With x = x̄ + x̃e^{iωt}, q = q̄ + q̃e^{iωt}, the semi-discrete d(Vq)/dt + R(q,x,ẋ) = 0
// gives, to first order,
//   (∂R/∂q + iωV̄) q̃ = −[ ∂R/∂x·x̃ + iω (∂R/∂ẋ·x̃ + (∂V/∂x·x̃) q̄) ]
// and the loads L(q,x,ẋ) perturb as
//   L̃ = ∂L/∂q·q̃ + ∂L/∂x·x̃ + iω ∂L/∂ẋ·x̃.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "physics/loads.hpp"
#include "physics/surface.hpp"

namespace sdeu {

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

inline std::vector<Dual> make_dual(const std::vector<double> &x, const std::vector<double> *dx, double scale = 1.0) {
  std::vector<Dual> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    out[i] = Dual(x[i], Eigen::Matrix<double, 1, 1>(dx ? scale * (*dx)[i] : 0.0));
  return out;
}

inline double tangent(const Dual &x) { return x.derivatives().size() ? x.derivatives()[0] : 0.0; }

// The three real vectors of the motion source of one mode:
//   dR_dx    = ∂R/∂x·x̃, dR_dxdot = ∂R/∂ẋ·x̃, dV_q = (∂V/∂x·x̃) q̄ (per cell, NV values).
struct MotionSource {
  std::vector<double> dR_dx, dR_dxdot, dV_q;
};

// One forward-AD pass with two directions: slot 0 moves the nodes by x̃
// (metrics and volumes), slot 1 gives them the velocity x̃ (face velocities,
// grid fluxes); the face velocities are zero on the mean grid, so slot 0
// sees no grid flux, as ∂R/∂x at ẋ = 0 should.
template <int D>
MotionSource motion_source(const Connectivity &conn, const Scheme<D> &s, const std::vector<double> &X,
                           const std::vector<double> &q, const std::vector<double> &dX) {
  constexpr int NV = D + 2;
  using Dual2 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2, 1>>;
  std::vector<Dual2> Xd(X.size()), Xdot(X.size()), qd(q.size()), R(q.size());
  for (std::size_t i = 0; i < X.size(); ++i) {
    Xd[i] = Dual2(X[i], Eigen::Vector2d(dX[i], 0.0));
    Xdot[i] = Dual2(0.0, Eigen::Vector2d(0.0, dX[i]));
  }
  for (std::size_t i = 0; i < q.size(); ++i) qd[i] = Dual2(q[i], Eigen::Vector2d::Zero());
  const Geometry<Dual2> g = compute_geometry<Dual2>(conn, Xd.data(), Xdot.data());
  residual<D, Dual2>(conn, s, g, qd.data(), R.data());
  MotionSource m;
  m.dR_dx.resize(q.size());
  m.dR_dxdot.resize(q.size());
  m.dV_q.resize(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    m.dR_dx[i] = R[i].derivatives()[0];
    m.dR_dxdot[i] = R[i].derivatives()[1];
  }
  for (std::size_t c = 0; c < conn.cells; ++c)
    for (int k = 0; k < NV; ++k) m.dV_q[NV * c + k] = g.volume[c].derivatives()[0] * q[NV * c + k];
  return m;
}

// Directional derivative of the loads (and surface pressure) along
// (δq, δx, δẋ) at the mean state; any of the directions may be null.
template <int D> struct LoadTangent {
  double CL, CD, CM;
  std::vector<double> cp;                 // per wall face, the order of surface_pressure
  std::vector<double> generalized_force;  // Σ_f δF_f · h_i(x̄_f) / q∞ for each weight set h_i
};

// `mode_weights[i]` holds h_i at each wall face (D values per face, order of
// surface_pressure), for the generalized forces.
template <int D>
LoadTangent<D> load_tangent(const Connectivity &conn, const Scheme<D> &s, const LoadAxes &axes,
                            const std::vector<double> &X, const std::vector<double> &q, const std::vector<double> *dq,
                            const std::vector<double> *dX, const std::vector<double> *dXdot,
                            const std::vector<std::vector<double>> &mode_weights, const double *dref = nullptr) {
  const std::vector<Dual> qd = make_dual(q, dq), Xd = make_dual(X, dX);
  const std::vector<double> zero(X.size(), 0.0);
  const std::vector<Dual> Xdot = make_dual(zero, dXdot);
  const Geometry<Dual> g = compute_geometry<Dual>(conn, Xd.data(), Xdot.data());
  LoadTangent<D> t;
  LoadAxes a = axes;
  const Loads<Dual> L = integrate_loads<D, Dual>(conn, s, g, Xd.data(), qd.data(), a, dref);
  t.CL = tangent(L.CL);
  t.CD = tangent(L.CD);
  t.CM = tangent(L.CM);
  const auto sp = surface_pressure<D, Dual>(conn, s, g, X.data(), qd.data(), axes.q_inf);
  for (const auto &pt : sp) t.cp.push_back(tangent(pt.cp));
  for (const auto &h : mode_weights) {
    double Q = 0.0;
    std::size_t k = 0;
    for (const auto &pt : sp) {
      const Vector<Dual, D> F = wall_force<D, Dual>(s, conn.faces[pt.face], g, pt.face, qd.data());
      for (int d = 0; d < D; ++d) Q += tangent(F[d]) * h[D * k + d];
      ++k;
    }
    t.generalized_force.push_back(Q / (axes.q_inf * (D == 3 ? axes.span : 1.0)));
  }
  return t;
}

} // namespace sdeu
