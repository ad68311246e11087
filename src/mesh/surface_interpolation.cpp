#include "mesh/surface_interpolation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sdeu {

namespace {

double kernel(const double *a, const double *b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
  return r * r * r;
}

} // namespace

namespace {

// The given points without exact repeats (a node shared by two blocks, given
// once per block); a point repeated with another value is an error.
void unique_points(const std::vector<double> &p, const std::vector<double> &v, std::vector<double> *up,
                   std::vector<double> *uv) {
  const std::size_t n = p.size() / 3;
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  auto key = [&](std::size_t k) { return std::array<double, 3>{p[3 * k], p[3 * k + 1], p[3 * k + 2]}; };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = order[i];
    if (i > 0 && key(k) == key(order[i - 1])) {
      const std::size_t j = order[i - 1];
      if (v[3 * k] != v[3 * j] || v[3 * k + 1] != v[3 * j + 1] || v[3 * k + 2] != v[3 * j + 2])
        throw std::runtime_error("point (" + std::to_string(p[3 * k]) + ", " + std::to_string(p[3 * k + 1]) + ", " +
                                 std::to_string(p[3 * k + 2]) + ") is given twice with different displacements");
      continue;
    }
    for (int d = 0; d < 3; ++d) up->push_back(p[3 * k + d]), uv->push_back(v[3 * k + d]);
  }
}

} // namespace

SurfaceInterpolant::SurfaceInterpolant(const std::vector<double> &given_points, const std::vector<double> &given_values,
                                       std::size_t max_points) {
  if (given_points.empty() || given_points.size() != given_values.size())
    throw std::runtime_error("surface interpolation: no points");
  std::vector<double> points, values;
  unique_points(given_points, given_values, &points, &values);
  points_ = points;
  const std::size_t n = points.size() / 3;
  if (n > max_points)
    throw std::runtime_error("surface interpolation: " + std::to_string(n) + " points, more than " +
                             std::to_string(max_points) + " (the dense spline fit): give the mode at fewer points");
  // principal axes of the points, those with extent above round-off
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) c += Eigen::Vector3d(points[3 * k], points[3 * k + 1], points[3 * k + 2]);
  c /= double(n);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d = Eigen::Vector3d(points[3 * k], points[3 * k + 1], points[3 * k + 2]) - c;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const double top = es.eigenvalues().maxCoeff();
  for (int a = 0; a < 3; ++a)
    if (es.eigenvalues()[a] > 1e-16 * top)
      for (int d = 0; d < 3; ++d) axes_.push_back(es.eigenvectors()(d, a));
  for (int d = 0; d < 3; ++d) centre_[d] = c[d];
  const int na = int(axes_.size() / 3), m = 1 + na;
  // [Φ P; Pᵀ 0] [λ; c] = [v; 0]
  const int N = int(n) + m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(N, 3);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) A(i, j) = kernel(&points[3 * i], &points[3 * j]);
    A(i, n) = A(n, i) = 1.0;
    for (int a = 0; a < na; ++a) {
      double t = 0.0;
      for (int d = 0; d < 3; ++d) t += (points[3 * i + d] - centre_[d]) * axes_[3 * a + d];
      A(i, n + 1 + a) = A(n + 1 + a, i) = t;
    }
    for (int d = 0; d < 3; ++d) rhs(i, d) = values[3 * i + d];
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  const Eigen::MatrixXd x = lu.solve(rhs);
  // repeated points make the system singular: the solve then fails to satisfy it
  const double res = (A * x - rhs).norm(), scale = rhs.norm() + 1e-300;
  if (!x.allFinite() || !(res <= 1e-8 * scale))
    throw std::runtime_error("surface interpolation: the points do not determine a spline (repeated points?)");
  lambda_.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) lambda_[3 * k + d] = x(k, d);
  affine_.resize(3 * m);
  for (int a = 0; a < m; ++a)
    for (int d = 0; d < 3; ++d) affine_[3 * a + d] = x(n + a, d);
}

void SurfaceInterpolant::evaluate(const double *p, double *value) const {
  const std::size_t n = points_.size() / 3;
  const int na = int(axes_.size() / 3);
  for (int d = 0; d < 3; ++d) value[d] = affine_[d];
  for (int a = 0; a < na; ++a) {
    double t = 0.0;
    for (int d = 0; d < 3; ++d) t += (p[d] - centre_[d]) * axes_[3 * a + d];
    for (int d = 0; d < 3; ++d) value[d] += affine_[3 * (1 + a) + d] * t;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double phi = kernel(p, &points_[3 * k]);
    for (int d = 0; d < 3; ++d) value[d] += lambda_[3 * k + d] * phi;
  }
}

} // namespace sdeu
