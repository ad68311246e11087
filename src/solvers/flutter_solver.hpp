// Flutter of the typical section (flutter_model.hpp) from tabulated GAFs.
//
// p-k method (Hassig 1971, J. Aircraft 8(11); Hodges & Pierce 2011, Sec. 5.6):
// at each speed U_r, for each branch, the eigenvalue p of Eq. (1),
//   [p^2 M_s + K_s - U_r^2/(2 pi mu) A(k)] x = 0,
// with A at the matched reduced frequency k_red = 2 Im(p)/U_r (fixed-point
// iteration); flutter where Re(p) of a branch crosses zero upward at a
// frequency > 0. Damping g = 2 Re(p)/Im(p) (equivalent structural damping).
//
// k method (V-g; Scanlan & Rosenbaum 1951; Bisplinghoff et al. 1955, Sec. 9-6):
// assumed harmonic motion, artificial structural damping g on K_s:
//   (1 + i g) K_s x = w^2 [M_s + A(k)/(2 pi mu kb^2)] x,   kb = k_red/2,
// lambda = (1 + i g)/w^2 an eigenvalue of K_s^-1 [...]: w = 1/sqrt(Re lambda),
// g = Im lambda / Re lambda, U_r = w / kb; flutter where g crosses zero upward
// as U_r grows (k falls). At g = 0 both methods solve the same determinant,
// so they agree on the flutter point up to the root-finding tolerance.
//
// Divergence (a zero-frequency root): det(K_s - q A(0)) = 0, q = U_r^2/(2 pi mu),
// the least positive real root; reported apart, never as flutter.
// PETSc-free (sdeu_core): tests/test_flutter.cpp.
#pragma once

#include <string>
#include <vector>

#include "solvers/flutter_gaf_table.hpp"
#include "solvers/flutter_model.hpp"

namespace sdeu {

enum class FlutterMethod { PK, K };

struct FlutterOptions {
  FlutterMethod method = FlutterMethod::PK;
  double speed_min = 0.05, speed_max = 3.0; // speed index range of the sweep (-flutter_speed_range)
  int speeds = 200;                         // points of the sweep (-flutter_speeds)
  double speed_tol = 1e-6;                  // flutter speed index located to this (relative)
};

struct BranchPoint {
  double speed_index = 0, reduced_speed = 0, frequency_ratio = 0, damping = 0, k_red = 0;
  bool extrapolated = false; // k_red outside the computed list
};

struct FlutterPoint {
  int branch = 0;
  double speed_index = 0, reduced_speed = 0, frequency_ratio = 0, k_red = 0;
  bool extrapolated = false;
};

struct FlutterResult {
  std::string method;
  std::vector<std::vector<BranchPoint>> branches;
  std::vector<FlutterPoint> flutter; // by speed, lowest first
  double divergence_speed_index = -1; // < 0: none in the range
};

// Everything below for N structural DOFs (FlutterStructure, flutter_model.hpp;
// branches numbered from the lowest structural frequency), and for the
// typical section as its N = 2 instance (section_structure).

// Frequencies in vacuum, omega / omega_ref (omega_alpha), ascending.
std::vector<double> structural_frequencies(const FlutterStructure &s);
std::vector<double> structural_frequencies(const TypicalSection &s);

FlutterResult solve_flutter(const FlutterStructure &s, const GafTable &gaf, const FlutterOptions &o);
FlutterResult solve_flutter(const TypicalSection &s, const GafTable &gaf, const FlutterOptions &o);

// One p-k solution: the eigenvalue p (per omega_alpha) of Eq. (1) at reduced
// speed u_r matched to its k, starting from p0. Throws when it does not converge.
std::complex<double> pk_eigenvalue(const FlutterStructure &s, const GafTable &gaf, double u_r, std::complex<double> p0,
                                   double *k_red = nullptr);
std::complex<double> pk_eigenvalue(const TypicalSection &s, const GafTable &gaf, double u_r, std::complex<double> p0,
                                   double *k_red = nullptr);

// The least positive divergence speed index (< 0 if none): det(K_s - q Re A(0)) = 0.
double divergence_speed_index(const FlutterStructure &s, const GafTable &gaf);
double divergence_speed_index(const TypicalSection &s, const GafTable &gaf);

} // namespace sdeu
