// The pieces of the aeroelastic time domain that do not need a flow:
// the structural BDF step of the typical section (flutter_time_integration.hpp),
// the BDF2 image of an eigenvalue, the coupling's load vector against Eq. (1)
// of flutter_model.hpp, and the matrix pencil fit (flutter_response_fit.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "solvers/flutter_response_fit.hpp"
#include "solvers/flutter_solver.hpp"
#include "solvers/flutter_time_integration.hpp"

using namespace sdeu;
using C = std::complex<double>;

namespace {
// Isogai's case A (cases/isogai_a.opts)
TypicalSection isogai() {
  TypicalSection s;
  s.a = -2.0, s.x_alpha = 1.8, s.r_alpha2 = 3.48, s.omega_ratio = 1.0, s.mu = 60.0;
  return s;
}
} // namespace

// BDF2 on y' = λy: the samples grow by exactly exp(bdf2_image(λ) dt) per step
// once the parasitic root (|w| ≈ 1/3 per step) has died out
TEST(Aeroelastic, Bdf2ImageIsTheDiscreteEigenvalue) {
  const C lambda(-0.05, 1.7);
  const double dt = 2 * M_PI / 40;
  C y_old = 1.0, y = std::exp(lambda * dt); // exact start: the parasitic root is excited a little
  for (int n = 1; n < 200; ++n) {
    const C y_new = (4.0 * y - y_old) / (3.0 - 2.0 * lambda * dt);
    y_old = y, y = y_new;
  }
  const C y_next = (4.0 * y - y_old) / (3.0 - 2.0 * lambda * dt);
  const C measured = std::log(y_next / y) / dt, image = bdf2_image(lambda, dt);
  EXPECT_LT(std::abs(measured - image), 1e-12);
  // and it is λ to O(λ³dt²): here |λ dt|² = 0.07
  EXPECT_LT(std::abs(image - lambda), 0.05 * std::abs(lambda));
  EXPECT_GT(std::abs(image - lambda), 1e-4);
}

// the load vector of the coupling is Eq. (1)'s U_r²/(2πμ) A x for loads from
// any GAF matrix: C_up = Q_pp ξ + Q_pα α, C_M = Q_αp ξ + Q_αα α, ξ = −(h/b)/2
TEST(Aeroelastic, ForcingIsTheFlutterEquationsAeroTerm) {
  const TypicalSection s = isogai();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    Matrix2c Q;
    Q << C(u(rng), u(rng)), C(u(rng), u(rng)), C(u(rng), u(rng)), C(u(rng), u(rng));
    const Eigen::Vector2d x(u(rng), u(rng));
    const double Ur = 3.0 + trial;
    const double xi = -0.5 * x(0);
    // real loads of a real displacement: the in-phase parts
    const double C_up = (Q(0, 0) * xi + Q(0, 1) * x(1)).real(), C_M = (Q(1, 0) * xi + Q(1, 1) * x(1)).real();
    const Eigen::Vector2d f = section_forcing(s, Ur, C_up, C_M);
    const Eigen::Vector2cd ref = Ur * Ur / (2 * M_PI * s.mu) * section_aero_matrix(Q) * x.cast<C>();
    EXPECT_NEAR(f(0), ref(0).real(), 1e-13);
    EXPECT_NEAR(f(1), ref(1).real(), 1e-13);
  }
}

// The matrix pencil recovers two damped oscillations and a real lag
TEST(Aeroelastic, MatrixPencilRecoversDampedModes) {
  const double dt = 0.05;
  std::vector<double> y;
  for (int k = 0; k < 400; ++k) {
    const double t = k * dt;
    y.push_back(1.0 * std::exp(-0.02 * t) * std::cos(1.3 * t + 0.4) + 0.3 * std::exp(0.05 * t) * std::cos(0.7 * t - 1.0) +
                0.2 * std::exp(-0.5 * t));
  }
  const auto modes = fit_damped_modes(y, dt);
  ASSERT_EQ(modes.size(), 3u);
  int found = 0;
  for (const auto &m : modes) {
    if (std::abs(m.frequency - 1.3) < 1e-6) {
      EXPECT_NEAR(m.growth, -0.02, 1e-9);
      EXPECT_NEAR(m.amplitude, 1.0, 1e-8);
      EXPECT_NEAR(m.log_decrement(), 2 * M_PI * 0.02 / 1.3, 1e-8);
      ++found;
    } else if (std::abs(m.frequency - 0.7) < 1e-6) {
      EXPECT_NEAR(m.growth, 0.05, 1e-9);
      EXPECT_NEAR(m.amplitude, 0.3, 1e-8);
      ++found;
    } else {
      EXPECT_NEAR(m.frequency, 0.0, 1e-12);
      EXPECT_NEAR(m.growth, -0.5, 1e-8);
      ++found;
    }
  }
  EXPECT_EQ(found, 3);
  // sorted by the amplitude at the end of the window: the growing one first
  // (0.3 e^{1} = 0.82 against e^{-0.4} = 0.67)
  EXPECT_NEAR(modes[0].frequency, 0.7, 1e-6);
}

// Zero aerodynamics: the structural BDF step alone. The free vibration of the
// section shows its two vacuum frequencies (structural_frequencies), mapped
// by bdf2_image, to the fit's precision; the BDF2 damping is the image's.
TEST(Aeroelastic, VacuumResponseHasTheStructuralFrequencies) {
  const TypicalSection s = isogai();
  const std::vector<double> w = structural_frequencies(s);
  ASSERT_EQ(w.size(), 2u);
  const int spp = 64;
  const double dtau = 2 * M_PI / spp;
  SectionHistory h;
  h.x = Eigen::Vector2d(0.0, 0.01);
  h.x_old = h.x;
  std::vector<double> alpha{h.x(1)};
  for (int n = 0; n < 20 * spp; ++n) {
    const BdfCoefficients bdf = bdf_coefficients(n > 0, dtau);
    const Eigen::Vector2d x = section_bdf_step(s, bdf, h, Eigen::Vector2d::Zero());
    section_advance(&h, x, section_bdf_velocity(bdf, h, x));
    alpha.push_back(x(1));
  }
  // after the BDF1 start and the parasitic roots (|w| ≤ 1/3 per step)
  const auto modes = fit_damped_modes(std::vector<double>(alpha.begin() + spp, alpha.end()), dtau, 4);
  ASSERT_EQ(modes.size(), 2u);
  for (double wi : w) {
    const C image = bdf2_image(C(0.0, wi), dtau);
    bool matched = false;
    for (const auto &m : modes)
      if (std::abs(m.frequency - image.imag()) < 1e-8 * wi) {
        EXPECT_NEAR(m.growth, image.real(), 1e-8 * wi);
        matched = true;
      }
    EXPECT_TRUE(matched) << "vacuum frequency " << wi << " (BDF2: " << image.imag() << ") not in the response";
    EXPECT_LT(image.real(), 0.0); // BDF2 damps
  }
}
