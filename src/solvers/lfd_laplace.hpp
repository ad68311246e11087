// The generalized aerodynamic forces at a complex Laplace variable, from the
// lfd operator itself (no table, no interpolation): the fluid perturbation
// of mode j at s (motion x̃_j e^{st}),
//   (∂R/∂q + sV) w_j = b0_j + s b1_j,   b0 = −∂R/∂x·x̃,  b1 = −(∂R/∂ẋ·x̃ + (∂V/∂x·x̃) q̄),
// and its loads Q_ij(s). This is Eq. (9) of the lfd (lfd_solver.hpp) with iω
// replaced by s: the discrete system is linear in iω, so s = ρ + iω enters
// the operator as J + ρV + iωV and the motion terms as ρ·(…) + iω·(…).
// Q(s) is analytic in s; its derivative follows from one more solve with the
// same operator (and preconditioner):
//   (∂R/∂q + sV) ∂w/∂s = b1 − V w,   ∂Q/∂s = ∂L/∂q ∂w/∂s + ∂L/∂ẋ·x̃.
// Nondimensional: κ = s c_ref/U∞ (κ = i k_red for harmonic motion), so
// Q(i k) is the lfd GAF at k_red = k (tests/petsc_complex_lfd.cpp checks
// that, and ∂Q/∂κ against finite differences along the real and the
// imaginary axis).
// The coupled aeroelastic eigenproblem (Badcock & Woodgate, AIAA J. 48(6),
// 2010) uses it: solvers/flutter_schur.hpp. Complex PETSc only.
#pragma once

#include <Eigen/Dense>

#include "solvers/lfd_solver.hpp"

namespace sdeu {

struct LaplaceGafStats {
  int evaluations = 0, solves = 0, iterations = 0, preconditioners = 0;
  double seconds = 0.0;
};

template <int D> class LaplaceGaf {
public:
  LaplaceGaf() = default;
  LaplaceGaf(const LaplaceGaf &) = delete;
  LaplaceGaf &operator=(const LaplaceGaf &) = delete;
  ~LaplaceGaf();

  // p and qbar are referenced, not copied: they outlive this object.
  PetscErrorCode setup(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &qbar, const LfdOptions &o);
  // Q(κ) (modes × modes, order of o.modes) and, when dQ is given, ∂Q/∂κ.
  PetscErrorCode evaluate(cplx kappa, Eigen::MatrixXcd *Q, Eigen::MatrixXcd *dQ);
  const LaplaceGafStats &stats() const { return stats_; }
  std::size_t modes() const { return sys_.modes.size(); }

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  const FlowProblem<D> *p_ = nullptr;
  const std::vector<double> *qbar_ = nullptr;
  LfdSystem sys_;
  std::vector<Vec> x_, b_, dx_, db_;
  std::vector<LfdEntry> static_part_; // ∂L/∂x·x̃ and the second variation: the loads at q̃ = 0, s = 0
  LaplaceGafStats stats_;
  PetscErrorCode solve(std::vector<Vec> &b, std::vector<Vec> &x);
};

} // namespace sdeu
