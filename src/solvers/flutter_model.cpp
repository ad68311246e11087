// The typical section's matrices and Eq. (2) of flutter_model.hpp.
#include "solvers/flutter_model.hpp"

#include <stdexcept>
#include <string>

namespace sdeu {

Matrix2c TypicalSection::mass() const {
  Matrix2c m;
  m << 1.0, x_alpha, x_alpha, r_alpha2;
  return m;
}

Matrix2c TypicalSection::stiffness() const {
  using C = std::complex<double>;
  Matrix2c k = Matrix2c::Zero();
  k(0, 0) = omega_ratio * omega_ratio * C(1.0, g_h);
  k(1, 1) = r_alpha2 * C(1.0, g_alpha);
  return k;
}

Matrix2c section_aero_matrix(const Matrix2c &gaf) {
  Matrix2c a;
  a << gaf(0, 0), -2.0 * gaf(0, 1), -2.0 * gaf(1, 0), 4.0 * gaf(1, 1);
  return a;
}

FlutterStructure section_structure(const TypicalSection &s) {
  FlutterStructure f;
  f.names = {"plunge", "pitch"};
  f.lfd_modes = {"plunge", "pitch"};
  f.mass = s.mass(), f.stiffness = s.stiffness();
  f.aero_scale = Eigen::Vector2d(-1.0, 2.0); // Eq. (2): A = T Q T
  f.mu = s.mu;
  return f;
}

void check_typical_section(const TypicalSection &s) {
  auto bad = [](const std::string &what, double v) {
    throw std::invalid_argument("typical section: " + what + " = " + std::to_string(v));
  };
  if (!(s.mu > 0.0)) bad("-flutter_mu (mass ratio, must be > 0)", s.mu);
  if (!(s.r_alpha2 > 0.0)) bad("-flutter_ralpha2 (must be > 0)", s.r_alpha2);
  if (!(s.omega_ratio > 0.0)) bad("-flutter_omega_ratio (must be > 0)", s.omega_ratio);
  // positive definite mass: r_alpha^2 > x_alpha^2 (the radius of gyration
  // about the elastic axis exceeds the offset of the centre of mass)
  if (!(s.r_alpha2 > s.x_alpha * s.x_alpha))
    bad("-flutter_ralpha2 (must exceed x_alpha^2 = " + std::to_string(s.x_alpha * s.x_alpha) + ")", s.r_alpha2);
  if (s.a < -4.0 || s.a > 4.0) bad("-flutter_a (elastic axis, semichords aft of mid-chord)", s.a);
}

} // namespace sdeu
