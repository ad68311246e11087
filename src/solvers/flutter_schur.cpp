// The bordered Newton iterations of flutter_schur.hpp.
#include "solvers/flutter_schur.hpp"

#include <cmath>
#include <stdexcept>

namespace sdeu {

namespace {

using cplx = std::complex<double>;
using Mat = Eigen::MatrixXcd;
using Vec = Eigen::VectorXcd;

struct Terms {
  Mat S, Sp, A, dA;
};

// S, ∂S/∂p and the aerodynamics at (p, u_r)
Terms terms(const SchurModel &m, double u_r, cplx p) {
  Terms t;
  const double q = u_r * u_r / (2.0 * M_PI * m.mu);
  m.aero(2.0 * p / u_r, &t.A, &t.dA);
  const Eigen::Index n = m.mass.rows();
  if (t.A.rows() != n || t.A.cols() != n || t.dA.rows() != n || t.dA.cols() != n)
    throw std::runtime_error("schur: the aerodynamic matrix is " + std::to_string(t.A.rows()) + " x " +
                             std::to_string(t.A.cols()) + " for " + std::to_string(n) + " structural DOFs");
  t.S = p * p * m.mass + m.stiffness - q * t.A;
  t.Sp = 2.0 * p * m.mass - q * (2.0 / u_r) * t.dA;
  return t;
}

Mat bordered(const Mat &S, const Vec &Spx, const Vec &c) {
  const Eigen::Index n = S.rows();
  Mat B = Mat::Zero(n + 1, n + 1);
  B.topLeftCorner(n, n) = S;
  B.topRightCorner(n, 1) = Spx;
  B.bottomLeftCorner(1, n) = c.adjoint();
  return B;
}

} // namespace

SchurEigen schur_eigenvalue(const SchurModel &m, double u_r, cplx p0, const Vec &x0, const SchurOptions &o,
                            int *evaluations) {
  if (!(u_r > 0)) throw std::invalid_argument("schur: reduced speed " + std::to_string(u_r) + " is not > 0");
  const Eigen::Index n = m.mass.rows();
  SchurEigen e;
  e.p = p0;
  Terms t = terms(m, u_r, p0);
  if (evaluations) ++*evaluations;
  if (x0.size() == n) e.x = x0;
  else { // the null vector of S(p0): its right singular vector of the least singular value
    Eigen::JacobiSVD<Mat> svd(t.S, Eigen::ComputeFullV);
    e.x = svd.matrixV().col(n - 1);
  }
  const Vec c = e.x / e.x.squaredNorm(); // cᴴx = 1 at the start
  for (int it = 0; it < o.max_eigen_iterations; ++it) {
    Vec rhs(n + 1);
    rhs.head(n) = -(t.S * e.x);
    rhs(n) = -(c.dot(e.x) - 1.0);
    const Vec d = bordered(t.S, t.Sp * e.x, c).partialPivLu().solve(rhs);
    e.x += d.head(n);
    e.p += d(n);
    e.iterations = it + 1;
    t = terms(m, u_r, e.p);
    if (evaluations) ++*evaluations;
    if (std::abs(d(n)) < o.eigen_tol * (1.0 + std::abs(e.p))) {
      // dp/dU_r: the same bordered matrix, right-hand side −[S_U x; 0]
      const double q = u_r * u_r / (2.0 * M_PI * m.mu);
      const Mat Su = -(u_r / (M_PI * m.mu)) * t.A + q * (2.0 * e.p / (u_r * u_r)) * t.dA;
      Vec r = Vec::Zero(n + 1);
      r.head(n) = -(Su * e.x);
      e.dp_du = bordered(t.S, t.Sp * e.x, c).partialPivLu().solve(r)(n);
      return e;
    }
  }
  throw std::runtime_error("schur: the eigenvalue did not converge at U/(b w_alpha) = " + std::to_string(u_r) +
                           " from p = " + std::to_string(p0.real()) + " + " + std::to_string(p0.imag()) + "i");
}

SchurFlutter schur_flutter_point(const SchurModel &m, double u_r0, cplx p0, const SchurOptions &o) {
  SchurFlutter f;
  double u = u_r0;
  cplx p = p0;
  Vec x;
  for (int it = 0; it < o.max_speed_iterations; ++it) {
    const SchurEigen e = schur_eigenvalue(m, u, p, x, o, &f.aero_evaluations);
    f.eigen_iterations += e.iterations;
    f.speed_history.push_back(u), f.damping_history.push_back(e.p.real());
    f.speed_iterations = it + 1;
    if (!(std::abs(e.dp_du.real()) > 0))
      throw std::runtime_error("schur: d Re(p)/dU = 0 at U/(b w_alpha) = " + std::to_string(u) + ": no crossing");
    const double du = -e.p.real() / e.dp_du.real();
    if (std::abs(du) < o.speed_tol * u) {
      f.reduced_speed = u + du;
      f.p = e.p + e.dp_du * du;
      f.frequency_ratio = f.p.imag();
      f.k_red = 2.0 * f.p.imag() / f.reduced_speed;
      return f;
    }
    // a step limited to 20 % of the speed (far from the crossing)
    const double step = std::copysign(std::min(std::abs(du), 0.2 * u), du);
    p = e.p + e.dp_du * step, x = e.x;
    u += step;
  }
  throw std::runtime_error("schur: the flutter speed did not converge from U/(b w_alpha) = " + std::to_string(u_r0));
}

} // namespace sdeu
