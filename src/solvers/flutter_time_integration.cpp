// Eq. (3) of flutter_time_integration.hpp and its BDF step.
#include "solvers/flutter_time_integration.hpp"

#include <cmath>

namespace sdeu {

Eigen::Vector2d section_forcing(const TypicalSection &s, double reduced_speed, double C_up, double C_M) {
  const double q = reduced_speed * reduced_speed / (M_PI * s.mu);
  return Eigen::Vector2d(-q * C_up, 2.0 * q * C_M);
}

namespace {
Eigen::Matrix2d real_mass(const TypicalSection &s) {
  Eigen::Matrix2d m;
  m << 1.0, s.x_alpha, s.x_alpha, s.r_alpha2;
  return m;
}
} // namespace

Eigen::Vector2d section_bdf_step(const TypicalSection &s, const BdfCoefficients &bdf, const SectionHistory &h,
                                 const Eigen::Vector2d &f) {
  const Eigen::Matrix2d M = real_mass(s);
  Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
  K(0, 0) = s.omega_ratio * s.omega_ratio;
  K(1, 1) = s.r_alpha2;
  const Eigen::Vector2d r_x = -bdf.c_n * h.x + bdf.c_old * h.x_old;
  const Eigen::Vector2d r_v = -bdf.c_n * h.v + bdf.c_old * h.v_old;
  const Eigen::Matrix2d S = bdf.c_new * bdf.c_new * M + K;
  return S.partialPivLu().solve(f - M * (bdf.c_new * r_x + r_v));
}

Eigen::Vector2d section_bdf_velocity(const BdfCoefficients &bdf, const SectionHistory &h, const Eigen::Vector2d &x_new) {
  return bdf.c_new * x_new - bdf.c_n * h.x + bdf.c_old * h.x_old;
}

void section_advance(SectionHistory *h, const Eigen::Vector2d &x_new, const Eigen::Vector2d &v_new) {
  h->x_old = h->x;
  h->v_old = h->v;
  h->x = x_new;
  h->v = v_new;
}

std::complex<double> bdf2_image(std::complex<double> lambda, double dt) {
  const std::complex<double> z = 1.0 / (2.0 - std::sqrt(1.0 + 2.0 * lambda * dt));
  return std::log(z) / dt;
}

} // namespace sdeu
