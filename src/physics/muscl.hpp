// MUSCL extrapolation of conservative variables with the van Albada limiter,
// Eqs. 17–19 of Kreiselmaier & Laschka (2000):
//
//   q^L_{k+½} = q_k + ½ Ψ(r^L)(q_k − q_{k−1}),   r^L = (q_{k+1} − q_k)/(q_k − q_{k−1})
//   Ψ(r) = (r² + r)/(r² + 1)
//
// Written in the product form Ψ(a/b)·b = (a b² + a² b + ε(a + b))/(a² + b² + 2ε)
// (Anderson, Thomas & van Leer 1986), which equals Eq. 19 for ε = 0, is
// smooth (so the exact Jacobian and the linearised limiter of Eq. 20 exist),
// has no division by a vanishing difference, and is exact for linear data
// (a = b gives a) for every ε.
//
// ε is set per face as (K h)³ q_ref² (Venkatakrishnan 1995), h the cell size
// and q_ref the free-stream scale of the variable: at smooth extrema, where
// both differences are O(h²), the limiter then opens to the unlimited slope
// (a + b)/2 and the scheme stays second order; at shocks (differences O(1))
// it is Eq. 19. K = 0 gives the paper's limiter exactly (first order at every
// smooth extremum). ε depends on the reference grid only, frozen under
// motion, so R(q; x, ẋ) stays one fixed function.
#pragma once

#include "physics/gas.hpp"

namespace sdeu {

enum class Reconstruction { FirstOrder = 0, Muscl = 1 };

struct MusclOptions {
  Reconstruction order = Reconstruction::Muscl;
  // Frozen limiter (the paper's linearisation, Eq. 20 without Ψ̃): the van
  // Albada slope is a weighted mean w_a a + w_b b; frozen, the weights are
  // constants at the current state, so derivatives see them fixed while the
  // value is unchanged. Off: the limiter is linearised exactly.
  bool frozen_limiter = false;
  double limiter_k = 1.0;     // K of ε = (K h)³ q_ref²
  double epsilon_floor = 1e-12; // ε never below this (keeps 0/0 away)
};

// Limited slope of van Albada from the forward difference a and backward b.
template <class T> T van_albada_slope(const T &a, const T &b, double eps) {
  return (a * b * b + a * a * b + T(eps) * (a + b)) / (a * a + b * b + T(2.0 * eps));
}

// Face value on the side of cell `q0`, with `qm` the cell behind it and `qp`
// the cell across the face.
//
// Density and energy take the scalar limiter. The momentum takes it in
// vector form: the weighted mean w_a a + w_b b with w_a = (|b|² + ε)/(|a|² +
// |b|² + 2ε), w_b = (|a|² + ε)/(…), a, b the forward and backward momentum
// differences. For one component this is the scalar formula above; for two
// or three it does not depend on the orientation of the axes, so rotating
// the free stream and rotating the grid give the same discrete flow (a
// componentwise limiter of ρu, ρv clips the two components differently
// where the flow turns, at the leading edge: measured 0.45 % in dC_L/dα on a
// NACA 0012 at Mach 0.5, and it does not shrink with the grid).
template <int D, class T>
State<T, D> muscl_face_state(const State<T, D> &qm, const State<T, D> &q0, const State<T, D> &qp,
                             const MusclOptions &opt, const State<double, D> &eps) {
  if (opt.order == Reconstruction::FirstOrder) return q0;
  State<T, D> f;
  for (int m : {int(kDensity), energy_index<D>()}) {
    const T a = qp[m] - q0[m], b = q0[m] - qm[m];
    if (opt.frozen_limiter) {
      const double av = value(a), bv = value(b), den = av * av + bv * bv + 2.0 * eps[m];
      f[m] = q0[m] + T(0.5) * (T((bv * bv + eps[m]) / den) * a + T((av * av + eps[m]) / den) * b);
    } else {
      f[m] = q0[m] + T(0.5) * van_albada_slope(a, b, eps[m]);
    }
  }
  Vector<T, D> a, b;
  for (int d = 0; d < D; ++d) a[d] = qp[kMomentum + d] - q0[kMomentum + d], b[d] = q0[kMomentum + d] - qm[kMomentum + d];
  const double e = eps[kMomentum];
  T wa, wb;
  if (opt.frozen_limiter) {
    double aa = 0.0, bb = 0.0;
    for (int d = 0; d < D; ++d) aa += value(a[d]) * value(a[d]), bb += value(b[d]) * value(b[d]);
    wa = T((bb + e) / (aa + bb + 2.0 * e));
    wb = T((aa + e) / (aa + bb + 2.0 * e));
  } else {
    const T aa = dot<D>(a, a), bb = dot<D>(b, b), den = aa + bb + T(2.0 * e);
    wa = (bb + T(e)) / den;
    wb = (aa + T(e)) / den;
  }
  for (int d = 0; d < D; ++d) f[kMomentum + d] = q0[kMomentum + d] + T(0.5) * (wa * a[d] + wb * b[d]);
  return f;
}

// Face value where the cell behind q0 is missing (q0 next to a boundary):
// assume linear data, Ψ(1) = 1, which is q0 + ½(qp − q0).
template <int D, class T>
State<T, D> muscl_face_state_one_sided(const State<T, D> &q0, const State<T, D> &qp, const MusclOptions &opt) {
  if (opt.order == Reconstruction::FirstOrder) return q0;
  State<T, D> f;
  for (int m = 0; m < D + 2; ++m) f[m] = T(0.5) * (q0[m] + qp[m]);
  return f;
}

// Face value at a wall: the state extrapolated linearly from the two cells
// next to it, q_L + ½(q_L − q_LL) (the MUSCL extrapolation of Eq. 17 with
// Ψ = 1 on the index-spaced grid line), so the wall pressure is second-order
// accurate instead of the first-order cell-centre value. Unlimited: the two
// cells and the wall lie on one line of the smoothly stretched grid, and a
// shock meeting the wall is crossed along it, not across. The cell state
// where no second cell exists or the scheme is first order.
template <int D, class T>
State<T, D> wall_face_state(const State<T, D> *qLL, const State<T, D> &qL, const MusclOptions &opt) {
  if (opt.order == Reconstruction::FirstOrder || !qLL) return qL;
  State<T, D> f;
  for (int m = 0; m < D + 2; ++m) f[m] = T(1.5) * qL[m] - T(0.5) * (*qLL)[m];
  return f;
}

} // namespace sdeu
