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
template <int D, class T>
State<T, D> muscl_face_state(const State<T, D> &qm, const State<T, D> &q0, const State<T, D> &qp,
                             const MusclOptions &opt, const State<double, D> &eps) {
  if (opt.order == Reconstruction::FirstOrder) return q0;
  State<T, D> f;
  for (int m = 0; m < D + 2; ++m) {
    const T a = qp[m] - q0[m], b = q0[m] - qm[m];
    if (opt.frozen_limiter) {
      const double av = value(a), bv = value(b), den = av * av + bv * bv + 2.0 * eps[m];
      f[m] = q0[m] + T(0.5) * (T((bv * bv + eps[m]) / den) * a + T((av * av + eps[m]) / den) * b);
    } else {
      f[m] = q0[m] + T(0.5) * van_albada_slope(a, b, eps[m]);
    }
  }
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

} // namespace sdeu
