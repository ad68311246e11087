// The lfd operator of one Mach number of `sdeu flutter`, kept in this
// process (solvers/lfd_laplace.hpp): the generalized forces at any complex
// reduced frequency κ without a new grid, Jacobian or sweep. Used for the
// k-list refinement passes (κ = i k) and for -flutter_method schur (the
// flutter points refined on the coupled aeroelastic eigenproblem,
// solvers/flutter_schur.hpp), started from the p-k points of the GAF table.
// Complex PETSc build.
#pragma once

#include <memory>

#include <Eigen/Dense>

#include "cli/app.hpp"
#include "solvers/flutter_report.hpp"

namespace sdeu {

class FlowStage {
public:
  // Reads the grid, flow and lfd options of this Mach number's stage from
  // the options database (set by app_flutter) and the steady state in
  // ctx.output_dir; the lfd modes must be the structure's DOFs in order.
  static PetscErrorCode create(AppContext &ctx, const FlutterStructure &s, std::unique_ptr<FlowStage> *out);
  virtual ~FlowStage() = default;
  // Q(κ) and, when dQ is given, ∂Q/∂κ (modes in the structure's order)
  virtual PetscErrorCode gaf(std::complex<double> kappa, Eigen::MatrixXcd *Q, Eigen::MatrixXcd *dQ) = 0;
  virtual int evaluations() const = 0;
  virtual int solves() const = 0;
  virtual int krylov_iterations() const = 0;
  virtual int preconditioners() const = 0;
  virtual double seconds() const = 0;
};

// Replaces each p-k flutter point of out->result by the Schur one and
// records the iterations in out->schur; a point whose iterations fail keeps
// its p-k values (converged = false).
PetscErrorCode schur_flutter_stage(AppContext &ctx, const FlutterStructure &s, FlowStage &flow, FlutterMachResult *out);

} // namespace sdeu
