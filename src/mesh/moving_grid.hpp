// The moving-grid pieces of the time-domain solver's BDF2 dual time stepping
// (solvers/unsteady_solver.cpp), apart from PETSc so that unit tests check
// the same code:
//
//   R*(q) = (c_new V^{n+1} q − c_n V^n q^n + c_old V^{n−1} q^{n−1}) + R(q; x^{n+1}, G^{n+1})
//
// with the face grid fluxes G_f^{n+1} the BDF2 combination of the volumes the
// faces sweep between time levels, (3δV_f^{n+1} − δV_f^n)/(2Δt) (the first
// step BDF1, δV_f^1/Δt). Where Σ_f δV_f^{n+1} = V^{n+1} − V^n for every cell,
// the discrete geometric conservation law (Thomas & Lombard 1979) holds: a
// uniform flow satisfies R* = 0 and stays uniform. δV_f is the exact volume
// swept by the (bilinear, in 3D) face as its nodes move linearly from x^n to
// x^{n+1}: the time integral of the exact face grid flux of geometry.hpp, a
// quadratic in t that Simpson's rule integrates exactly. So the GCL holds to
// round-off on any deforming grid, 2D or 3D (tests/test_moving_grid.cpp,
// tests/test_gcl3d.cpp).
#pragma once

#include <vector>

#include "mesh/connectivity.hpp"

namespace sdeu {

// Coefficients of the BDF time term: c_new V^{n+1} q − c_n V^n q^n + c_old V^{n−1} q^{n−1}.
struct BdfCoefficients {
  double c_new, c_n, c_old;
};
// BDF2 (bdf2) or BDF1 (the first step, no level n−1).
BdfCoefficients bdf_coefficients(bool bdf2, double dt);

// Volume swept by each face as its nodes move linearly from X0 to X1
// (signed, positive along the face's area vector).
std::vector<double> swept_volumes(const Connectivity &conn, const std::vector<double> &X0, const std::vector<double> &X1);

// The face grid fluxes of the step from the swept volumes of this step (dV)
// and of the step before (dV_prev; unused for BDF1).
void bdf_grid_fluxes(bool bdf2, double dt, const std::vector<double> &dV, const std::vector<double> &dV_prev,
                     std::vector<double> *grid_flux);

} // namespace sdeu
