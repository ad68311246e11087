// Interpolation of a surface mode given at scattered points (the `file:`
// modes of motion_modes.hpp) to the wall nodes: a polyharmonic spline
//   s(p) = Σ_k λ_k |p − p_k|³ + c_0 + Σ_a c_a (p − p̄)·e_a,
// with Σ_k λ_k = 0 and Σ_k λ_k (p_k − p̄)·e_a = 0, fitted through the given
// displacements (one spline per component, one factorization for all three).
// Why this and not inverse-distance weights: the affine part reproduces any
// linear field exactly, so a rigid-body mode (pitch, plunge, a rigid
// rotation of a section) sampled at any points is carried over without
// error, and a smooth bending or torsion shape to the spline's accuracy
// (O(h²) and better), where Shepard weights flatten the field at each given
// point (zero gradient) and are first-order only. r³ is conditionally
// positive definite of order 2 in any dimension, so the system is regular
// for distinct points (the affine part spans only the points' own
// directions, so collinear or coplanar points are fine). The directions e_a are
// the principal axes of the points with non-zero extent: points that all lie
// in a plane (a planform-only structural model, z = 0) get a planar affine
// part, and the shape is then taken constant normal to that plane.
// Cost: a dense (N + 4)² LU once (N ≤ 3000 points: seconds), N per
// evaluation; N is the number of given points (a structural model's).
#pragma once

#include <vector>

namespace sdeu {

class SurfaceInterpolant {
public:
  SurfaceInterpolant() = default;
  // points and values: 3 per point; throws on repeated points or N above
  // `max_points` (the dense factorization's time and memory).
  SurfaceInterpolant(const std::vector<double> &points, const std::vector<double> &values, std::size_t max_points = 3000);
  void evaluate(const double *p, double *value) const;
  bool empty() const { return points_.empty(); }

private:
  std::vector<double> points_, lambda_; // λ: 3 per point
  double centre_[3] = {0, 0, 0};
  std::vector<double> axes_;            // e_a, 3 per direction
  std::vector<double> affine_;          // c: (1 + directions) × 3
};

} // namespace sdeu
