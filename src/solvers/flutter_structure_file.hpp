// A modal structural model for `sdeu flutter -flutter_structure FILE` (a wing
// with N generalized modes), read into the FlutterStructure of
// flutter_model.hpp. PETSc-free (sdeu_core).
//
// Generalized coordinates xi_i, mode shapes phi_i (grid lengths per unit
// xi_i; the lfd mode of each, e.g. a `file:` surface mode), generalized
// masses m_ij = ∫ rho_s phi_i . phi_j dV, stiffnesses k_i = m_ii omega_i^2
// (1 + i g_i). With the generalized forces F_i = q_inf S_ref c_ref Q_ij xi_j
// (sdeu's GAFs, per q_inf S_ref c_ref), motion xi e^{p omega_ref t},
// b_ref = c_ref/2 and U_r = U/(b_ref omega_ref), dividing by M_ref omega_ref^2:
//   [p^2 m/M_ref + k/(M_ref omega_ref^2) - U_r^2/(2 pi mu) Q(k_red)] xi = 0,
//   mu = M_ref / (pi rho_inf b_ref^2 S_ref c_ref),   k_red = omega c_ref/U,
// Eq. (1) with T = 1: q_inf S_ref c_ref/(M_ref omega_ref^2) = U_r^2/(2 pi mu).
// For a 2D section per unit span (S_ref = c_ref = c) with the plunge per
// chord, mu is the section's m/(pi rho b^2) (M_ref = m c^2): the typical
// section written as a modal model gives the same flutter point
// (tests/test_flutter.cpp).
//
// File (one item per line, # comments):
//   mu MU                                   the mass ratio above
//   mode NAME MASS FREQUENCY DAMPING LFD_MODE
//        MASS = m_ii/M_ref, FREQUENCY = omega_i/omega_ref (uncoupled:
//        k_i = m_ii omega_i^2), DAMPING = g_i, LFD_MODE an -lfd_modes entry
//        (plunge, pitch, flap, file:PATH; PATH relative to this file)
//   coupling NAME1 NAME2 MASS               m_12/M_ref (symmetric), default 0
// Speed index V = U_r/sqrt(mu), frequencies per omega_ref.
#pragma once

#include <string>

#include "solvers/flutter_model.hpp"

namespace sdeu {

// Throws std::runtime_error naming the file, the line and what is wrong
// (unknown keyword, missing mu, a mode twice, a mass matrix that is not
// positive definite, ...).
FlutterStructure read_flutter_structure(const std::string &path);

} // namespace sdeu
