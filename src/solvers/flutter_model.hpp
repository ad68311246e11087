// The typical section (pitch-plunge airfoil on springs) in nondimensional
// form, and the conversion of sdeu's generalized aerodynamic forces into its
// aerodynamic matrix. PETSc-free (sdeu_core): the flutter solution
// (flutter_solver.hpp) and its tests use it directly.
//
// Structure: Bisplinghoff, Ashley & Halfman (1955), Sec. 9-6, Eqs. (9-25);
// Hodges & Pierce (2011), Eqs. (5.11)-(5.12). Semichord b, plunge h positive
// DOWN, pitch alpha nose-up about the elastic axis at a b aft of mid-chord,
// centre of mass x_alpha b aft of the elastic axis, I_alpha = m b^2 r_alpha^2,
// mu = m / (pi rho b^2), sigma = omega_h / omega_alpha:
//   m h'' + S_alpha alpha'' + m omega_h^2 (1 + i g_h) h   = -L        (L lift, up)
//   S_alpha h'' + I_alpha alpha'' + I_alpha omega_alpha^2 (1 + i g_alpha) alpha = M  (nose-up)
// With x = (h/b, alpha) e^{p omega_alpha t}, reduced speed U_r = U / (b omega_alpha)
// and speed index V = U_r / sqrt(mu), dividing by m b and m b^2:
//   [ p^2 M_s + K_s - U_r^2 / (2 pi mu) A(k) ] x = 0,                         (1)
//   M_s = [[1, x_alpha], [x_alpha, r_alpha^2]],
//   K_s = diag(sigma^2 (1 + i g_h), r_alpha^2 (1 + i g_alpha)),
// where A(k) is the aerodynamic matrix per q_inf / m (-L / (q_inf b) and
// M / (q_inf b^2) per unit h/b and alpha).
//
// From sdeu's GAFs (README, "Generalized aerodynamic forces"): Q_ij per q_inf c
// on the chord c = 2b, mode order (plunge, pitch), plunge xi per CHORD UP, so
// xi = -(h/b)/2; Q_plunge,j is the lift coefficient (up), Q_pitch,j the moment
// coefficient about the pitch axis = the elastic axis (per q_inf c^2):
//   L = q_inf 2b   [Q_pp xi + Q_pa alpha] = q_inf b   [-Q_pp h/b + 2 Q_pa alpha]
//   M = q_inf 4b^2 [Q_ap xi + Q_aa alpha] = q_inf b^2 [-2 Q_ap h/b + 4 Q_aa alpha]
// hence
//   A = [[ Q_pp, -2 Q_pa ], [ -2 Q_ap, 4 Q_aa ]].                               (2)
// The factors 2 and 4 are those between chord and semichord, the signs those
// of h down against xi up. The reduced frequency of the GAFs is on the chord:
// k_red = omega c / U = 2 omega b / U = 2 Im(p) / U_r.
// Check (tests/test_flutter.cpp): Theodorsen's loads written as sdeu GAFs
// (physics/theodorsen.hpp) through (2) give the same flutter determinant as
// the textbook form of Theodorsen's L and M.
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <string>
#include <vector>

namespace sdeu {

using Matrix2c = Eigen::Matrix2cd;

struct TypicalSection {
  double a = -0.5;           // elastic axis, semichords aft of mid-chord (-flutter_a)
  double x_alpha = 0.25;     // centre of mass aft of the elastic axis, semichords (-flutter_xalpha)
  double r_alpha2 = 0.5;     // (radius of gyration about the elastic axis / b)^2 (-flutter_ralpha2)
  double omega_ratio = 0.5;  // omega_h / omega_alpha (-flutter_omega_ratio)
  double mu = 20.0;          // m / (pi rho b^2) (-flutter_mu)
  double g_h = 0.0, g_alpha = 0.0; // structural damping (-flutter_damping)

  // the lfd pitch axis (and moment axis) on the chord c = 1
  double pitch_axis() const { return 0.5 * (1.0 + a); }
  Matrix2c mass() const;
  Matrix2c stiffness() const; // with the structural damping
};

// Eq. (2): sdeu's GAF matrix (plunge, pitch) -> the section's A
Matrix2c section_aero_matrix(const Matrix2c &gaf);

// Throws std::invalid_argument naming the parameter when the section is not
// a physical one (mu, r_alpha^2, omega_ratio > 0, positive definite mass).
void check_typical_section(const TypicalSection &s);

// N structural DOFs in the nondimensional form of Eq. (1),
//   [p^2 M + K - U_r^2/(2 pi mu) A(k)] x = 0,   A = T Q T,  T = diag(aero_scale),
// Q sdeu's GAFs of the DOFs' lfd modes. The typical section is the N = 2
// instance (section_structure: x = (h/b, alpha), T = diag(-1, 2), Eq. (2));
// a modal model (flutter_structure_file.hpp) has T = 1.
struct FlutterStructure {
  std::vector<std::string> names;     // per DOF
  std::vector<std::string> lfd_modes; // per DOF: its -lfd_modes entry
  Eigen::MatrixXcd mass, stiffness;   // M, K (with the structural damping)
  Eigen::VectorXd aero_scale;         // T
  double mu = 1.0;
  Eigen::Index dofs() const { return mass.rows(); }
  Eigen::MatrixXcd aero(const Eigen::MatrixXcd &gaf) const {
    return aero_scale.asDiagonal() * gaf * aero_scale.asDiagonal();
  }
};

FlutterStructure section_structure(const TypicalSection &s);

} // namespace sdeu
