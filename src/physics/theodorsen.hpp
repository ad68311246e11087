// Theodorsen's unsteady thin-airfoil loads in incompressible flow, written as
// sdeu's generalized aerodynamic forces, for the verification of the flutter
// solution (tests/test_flutter.cpp, tests/cli/flutter_theodorsen.sh).
//
// Theodorsen (1935), NACA Rep. 496; Bisplinghoff, Ashley & Halfman (1955),
// Aeroelasticity, Eqs. (5-308), (5-309); Hodges & Pierce (2011), Introduction
// to Structural Dynamics and Aeroelasticity, Eqs. (5.301)-(5.303). Semichord b,
// plunge h positive down, pitch alpha nose-up about the axis at a b aft of
// mid-chord, harmonic motion e^{i w t}, k = w b / U (semichord):
//   L = pi rho b^2 (h'' + U alpha' - b a alpha'')
//       + 2 pi rho U b C(k) [h' + U alpha + b (1/2 - a) alpha']            (lift, up)
//   M = pi rho b^2 [b a h'' - U b (1/2 - a) alpha' - b^2 (1/8 + a^2) alpha'']
//       + 2 pi rho U b^2 (a + 1/2) C(k) [h' + U alpha + b (1/2 - a) alpha'] (nose-up)
//   C(k) = H1(k) / (H1(k) + i H0(k)),  Hn = Hn^(2) = Jn - i Yn.
// In sdeu's convention (README, "Generalized aerodynamic forces": chord c = 2b
// = 1, per q_inf c, plunge xi per chord UP, h = -2 b xi, k_red = 2 k) these are
//   Q_plunge,plunge = 2 pi k^2 - 4 pi i k C
//   Q_plunge,pitch  = pi i k + pi a k^2 + 2 pi C (1 + i k (1/2 - a))
//   Q_pitch,plunge  = pi a k^2 - 2 pi i k (a + 1/2) C
//   Q_pitch,pitch   = -(pi/2)(1/2 - a) i k + (pi/2)(1/8 + a^2) k^2
//                     + pi (a + 1/2) C (1 + i k (1/2 - a))
// (per radian / per chord; the pitch row is C_M about the pitch axis, per
// q_inf c^2). Quasi-steady check: Q_plunge,pitch -> 2 pi, Q_pitch,pitch ->
// pi (a + 1/2) = 2 pi (x_p - 1/4), the lift at the quarter chord.
#pragma once

#include <cmath>
#include <complex>

namespace sdeu {

// C(k), k on the semichord (k > 0; C(0) = 1, the quasi-steady limit)
inline std::complex<double> theodorsen_function(double k) {
  using C = std::complex<double>;
  if (k <= 0.0) return 1.0;
  const C h0(std::cyl_bessel_j(0.0, k), -std::cyl_neumann(0.0, k));
  const C h1(std::cyl_bessel_j(1.0, k), -std::cyl_neumann(1.0, k));
  return h1 / (h1 + C(0.0, 1.0) * h0);
}

// The 2x2 GAF matrix in sdeu's conventions, modes ordered (plunge, pitch);
// k_red = w c / U on the chord c = 1, pitch axis at x/c = pitch_axis.
struct TheodorsenGaf {
  std::complex<double> q[2][2];
};

inline TheodorsenGaf theodorsen_gaf(double k_red, double pitch_axis) {
  using C = std::complex<double>;
  const double pi = M_PI, k = 0.5 * k_red, a = 2.0 * pitch_axis - 1.0;
  const C ck = theodorsen_function(k), i(0.0, 1.0);
  const C circ = 1.0 + i * k * (0.5 - a); // the 3/4-chord downwash of pitch, per alpha
  TheodorsenGaf g;
  g.q[0][0] = 2.0 * pi * k * k - 4.0 * pi * i * k * ck;
  g.q[0][1] = pi * i * k + pi * a * k * k + 2.0 * pi * ck * circ;
  g.q[1][0] = pi * a * k * k - 2.0 * pi * i * k * (a + 0.5) * ck;
  g.q[1][1] = -0.5 * pi * (0.5 - a) * i * k + 0.5 * pi * (0.125 + a * a) * k * k + pi * (a + 0.5) * ck * circ;
  return g;
}

} // namespace sdeu
