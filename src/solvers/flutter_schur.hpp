// The flutter point directly from the coupled aeroelastic eigenproblem
// (Badcock & Woodgate, "Bifurcation prediction of large-order aeroelastic
// models", AIAA J. 48(6), 2010; Woodgate & Badcock, AIAA J. 47(4), 2009).
//
// The coupled linear system of structure x and fluid perturbation w at a
// Laplace variable p (per ω_α, motion e^{p ω_α t}), with the fluid block
// (∂R/∂q + sV) w = (b0 + s b1) x eliminated, is its Schur complement onto
// the structural DOFs (flutter_model.hpp, Eq. (1) with k → complex):
//   S(p; U_r) x = [p² M_s + K_s − q(U_r) A(κ)] x = 0,
//   q = U_r²/(2πμ),  κ = s c/U = 2p/U_r  (κ = i k_red on the imaginary axis),
// A(κ) the exact aerodynamic matrix of the lfd operator at complex κ
// (lfd_laplace.hpp), not a table: no k interpolation, no p-k matching.
//
// Eigenvalue at fixed speed: Newton on (x, p) with the normalisation
// cᴴx = 1 (c the starting eigenvector),
//   [S     S_p x] [δx]     [S x      ]
//   [cᴴ    0    ] [δp] = − [cᴴx − 1  ],   S_p = 2p M_s − q (2/U_r) A'(κ),
// A' from one more solve per mode with the same operator. Converges
// quadratically from the p-k estimate (the eigenvalue p-k finds on the
// spline of tabulated GAFs).
// Flutter speed: Newton on Re p(U_r) = 0 with the exact dp/dU_r from the
// same bordered matrix (implicit function theorem, right-hand side
// −[S_U x; 0], S_U = −(U_r/(πμ)) A + q (2p/U_r²) A'(κ)).
// At Re p = 0 this and p-k solve the same determinant at real k: their
// difference is the k interpolation error of p-k (tests/test_flutter.cpp).
// PETSc-free (sdeu_core); the aerodynamics come in through a callback.
#pragma once

#include <Eigen/Dense>

#include <complex>
#include <functional>
#include <string>
#include <vector>

namespace sdeu {

// A(κ) (N × N, the structure's scaling: section_aero_matrix for the typical
// section) and, when dA is not null, dA/dκ. Throws on a failed solve.
using LaplaceAero = std::function<void(std::complex<double> kappa, Eigen::MatrixXcd *A, Eigen::MatrixXcd *dA)>;

struct SchurModel {
  Eigen::MatrixXcd mass, stiffness; // M_s, K_s (with the structural damping)
  double mu = 1.0;                  // mass ratio of q = U_r²/(2πμ)
  LaplaceAero aero;
};

struct SchurOptions {
  double speed_tol = 1e-7;   // |δU_r| / U_r at convergence of the speed
  double eigen_tol = 1e-10;  // |δp| / |p| at convergence of the eigenvalue
  int max_eigen_iterations = 30, max_speed_iterations = 30;
};

struct SchurEigen {
  std::complex<double> p;
  Eigen::VectorXcd x;
  std::complex<double> dp_du = 0.0; // dp/dU_r
  int iterations = 0;
};

struct SchurFlutter {
  double reduced_speed = 0, frequency_ratio = 0, k_red = 0;
  std::complex<double> p;
  int speed_iterations = 0, eigen_iterations = 0, aero_evaluations = 0;
  std::vector<double> speed_history, damping_history; // U_r and Re p per speed iterate
};

// The eigenvalue p of S(p; u_r) near p0 (eigenvector estimate x0; empty: the
// null vector of S(p0)) by the bordered Newton iteration above, and dp/dU_r.
// Throws std::runtime_error when it does not converge.
SchurEigen schur_eigenvalue(const SchurModel &m, double u_r, std::complex<double> p0, const Eigen::VectorXcd &x0,
                            const SchurOptions &o, int *evaluations = nullptr);

// The flutter point near (u_r0, p0 = i ω0): Re p(U_r) = 0 by Newton in U_r.
SchurFlutter schur_flutter_point(const SchurModel &m, double u_r0, std::complex<double> p0, const SchurOptions &o);

} // namespace sdeu
